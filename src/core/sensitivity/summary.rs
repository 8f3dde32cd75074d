//! The distribution of one output of a study: its mean, spread, quantiles and histogram.

use serde::Serialize;

/// Mean, standard deviation, quantiles and histogram of one output over the A and B samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub samples: usize,
    pub mean: f64,
    pub std: f64,
    pub q05: f64,
    pub q50: f64,
    pub q95: f64,
    pub min: f64,
    pub max: f64,
    /// Counts in 24 equal bins over [min, max].
    pub histogram: Vec<u32>,
}

/// Mean, std (ddof 1), the 5/50/95% quantiles (linear interpolation between order statistics,
/// NumPy's default), range and histogram.
pub fn summarise(values: &[f64]) -> Option<Summary> {
    if values.is_empty() {
        return None;
    }
    let n = values.len();
    let mut s = values.to_vec();
    s.sort_by(f64::total_cmp);
    let mean = s.iter().sum::<f64>() / n as f64;
    let std = if n > 1 {
        (s.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        0.0
    };
    let q = |p: f64| {
        let x = p * (n - 1) as f64;
        let i = x.floor() as usize;
        let f = x - i as f64;
        if i + 1 < n {
            s[i] + f * (s[i + 1] - s[i])
        } else {
            s[n - 1]
        }
    };
    let (min, max) = (s[0], s[n - 1]);
    let bins = 24;
    let mut histogram = vec![0u32; bins];
    for &x in &s {
        let b = if max > min {
            (((x - min) / (max - min)) * bins as f64).floor() as usize
        } else {
            0
        };
        histogram[b.min(bins - 1)] += 1;
    }
    Some(Summary {
        samples: n,
        mean,
        std,
        q05: q(0.05),
        q50: q(0.5),
        q95: q(0.95),
        min,
        max,
        histogram,
    })
}
