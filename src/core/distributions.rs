//! The distributions of the uncertain inputs and their inverse cumulative distribution
//! functions, which map a point u ∈ [0, 1) of the Sobol design onto an input value. Every
//! distribution is bounded (a truncated normal or log-normal), so its support can be checked
//! against the input's hard range before any sample is drawn.

use serde::{Deserialize, Serialize};

/// A bounded distribution of one input, in the input's unit.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Distribution {
    /// Uniform on [min, max].
    Uniform { min: f64, max: f64 },
    /// Normal N(mean, std²) truncated to [min, max].
    Normal {
        mean: f64,
        std: f64,
        min: f64,
        max: f64,
    },
    /// Log-normal: ln x ~ N(ln median, sigma_ln²), truncated to [min, max] (min > 0).
    LogNormal {
        median: f64,
        sigma_ln: f64,
        min: f64,
        max: f64,
    },
}

impl Distribution {
    /// The support [min, max].
    pub fn support(&self) -> (f64, f64) {
        match *self {
            Distribution::Uniform { min, max }
            | Distribution::Normal { min, max, .. }
            | Distribution::LogNormal { min, max, .. } => (min, max),
        }
    }

    /// The nominal value: the centre of a uniform, the mean of a normal, the median of a
    /// log-normal (before truncation).
    pub fn centre(&self) -> f64 {
        match *self {
            Distribution::Uniform { min, max } => 0.5 * (min + max),
            Distribution::Normal { mean, .. } => mean,
            Distribution::LogNormal { median, .. } => median,
        }
    }

    /// The inverse CDF at u ∈ [0, 1]: x = F⁻¹(F(a) + u (F(b) − F(a))) for the truncation to
    /// [a, b] of a normal (in x, or in ln x for the log-normal).
    pub fn quantile(&self, u: f64) -> f64 {
        let u = u.clamp(0.0, 1.0);
        match *self {
            Distribution::Uniform { min, max } => min + u * (max - min),
            Distribution::Normal {
                mean,
                std,
                min,
                max,
            } => truncated_normal(mean, std, min, max, u),
            Distribution::LogNormal {
                median,
                sigma_ln,
                min,
                max,
            } => libm::exp(truncated_normal(
                libm::log(median),
                sigma_ln,
                libm::log(min),
                libm::log(max),
                u,
            ))
            .clamp(min, max),
        }
    }
}

/// The quantile u of N(mean, std²) truncated to [a, b].
fn truncated_normal(mean: f64, std: f64, a: f64, b: f64, u: f64) -> f64 {
    let (fa, fb) = (normal_cdf((a - mean) / std), normal_cdf((b - mean) / std));
    let p = fa + u * (fb - fa);
    // Clamp: p may round to 0 or 1 where the truncation reaches far into a tail.
    (mean + std * inverse_normal_cdf(p.clamp(f64::MIN_POSITIVE, 1.0 - f64::EPSILON / 2.0)))
        .clamp(a, b)
}

/// The standard normal CDF Φ(z) = ½ erfc(−z/√2).
pub fn normal_cdf(z: f64) -> f64 {
    0.5 * libm::erfc(-z / std::f64::consts::SQRT_2)
}

// ANCHOR: as241
/// The inverse standard normal CDF Φ⁻¹(p), p ∈ (0, 1): algorithm AS 241 (PPND16), relative
/// accuracy about 1e-16.
///
/// # References
/// Wichura, M. J. (1988). Algorithm AS 241: The percentage points of the normal distribution.
/// Applied Statistics 37(3), 477–484.
pub fn inverse_normal_cdf(p: f64) -> f64 {
    if p <= 0.0 {
        return f64::NEG_INFINITY;
    }
    if p >= 1.0 {
        return f64::INFINITY;
    }
    let q = p - 0.5;
    if q.abs() <= 0.425 {
        let r = 0.180625 - q * q;
        return q * poly(&A, r) / poly(&B, r);
    }
    let r = if q < 0.0 { p } else { 1.0 - p };
    let r = (-libm::log(r)).sqrt();
    let x = if r <= 5.0 {
        let r = r - 1.6;
        poly(&C, r) / poly(&D, r)
    } else {
        let r = r - 5.0;
        poly(&E, r) / poly(&F, r)
    };
    if q < 0.0 {
        -x
    } else {
        x
    }
}

/// c₀ + c₁ r + … by Horner's rule.
fn poly(c: &[f64; 8], r: f64) -> f64 {
    c.iter().rev().fold(0.0, |acc, &k| acc * r + k)
}

const A: [f64; 8] = [
    3.387_132_872_796_366_5,
    1.331_416_678_917_843_8e2,
    1.971_590_950_306_551_3e3,
    1.373_169_376_550_946e4,
    4.592_195_393_154_987e4,
    6.726_577_092_700_87e4,
    3.343_057_558_358_813e4,
    2.509_080_928_730_122_7e3,
];
const B: [f64; 8] = [
    1.0,
    4.231_333_070_160_091e1,
    6.871_870_074_920_579e2,
    5.394_196_021_424_751e3,
    2.121_379_430_158_659_7e4,
    3.930_789_580_009_271e4,
    2.872_908_573_572_194_3e4,
    5.226_495_278_852_545e3,
];
const C: [f64; 8] = [
    1.423_437_110_749_683_5,
    4.630_337_846_156_546,
    5.769_497_221_460_691,
    3.647_848_324_763_204_5,
    1.270_458_252_452_368_4,
    2.417_807_251_774_506e-1,
    2.272_384_498_926_918_4e-2,
    7.745_450_142_783_414e-4,
];
const D: [f64; 8] = [
    1.0,
    2.053_191_626_637_759,
    1.676_384_830_183_803_8,
    6.897_673_349_851e-1,
    1.481_039_764_274_800_8e-1,
    1.519_866_656_361_645_7e-2,
    5.475_938_084_995_345e-4,
    1.050_750_071_644_416_9e-9,
];
const E: [f64; 8] = [
    6.657_904_643_501_103,
    5.463_784_911_164_114,
    1.784_826_539_917_291_3,
    2.965_605_718_285_048_7e-1,
    2.653_218_952_657_612_4e-2,
    1.242_660_947_388_078_4e-3,
    2.711_555_568_743_487_6e-5,
    2.010_334_399_292_288_1e-7,
];
const F: [f64; 8] = [
    1.0,
    5.998_322_065_558_88e-1,
    1.369_298_809_227_358e-1,
    1.487_536_129_085_061_5e-2,
    7.868_691_311_456_133e-4,
    1.846_318_317_510_054_8e-5,
    1.421_511_758_316_446e-7,
    2.044_263_103_389_939_7e-15,
];
// ANCHOR_END: as241

#[cfg(test)]
mod tests {
    use super::*;

    /// Φ(Φ⁻¹(p)) = p over eleven decades of the tail, and the quoted points of Wichura's
    /// paper: Φ⁻¹(0.975) = 1.959963984540054, Φ⁻¹(1e-10) = −6.361340902404056.
    #[test]
    fn as241_inverts_the_normal_cdf() {
        assert!((inverse_normal_cdf(0.975) - 1.959_963_984_540_054).abs() < 1e-14);
        assert!((inverse_normal_cdf(1e-10) + 6.361_340_902_404_056).abs() < 1e-12);
        assert_eq!(inverse_normal_cdf(0.5), 0.0);
        for k in 1..=999 {
            let p = k as f64 / 1000.0;
            let back = normal_cdf(inverse_normal_cdf(p));
            assert!((back - p).abs() < 1e-14, "p = {p}: {back}");
        }
        for e in 2..=300 {
            let p = 10f64.powi(-e);
            let back = normal_cdf(inverse_normal_cdf(p));
            assert!(((back - p) / p).abs() < 1e-12, "p = {p}: {back}");
        }
        assert!(inverse_normal_cdf(0.0).is_infinite() && inverse_normal_cdf(1.0).is_infinite());
    }

    #[test]
    fn quantiles_stay_in_the_support_and_are_monotone() {
        let ds = [
            Distribution::Uniform { min: 1.0, max: 3.0 },
            Distribution::Normal {
                mean: 2.0,
                std: 0.5,
                min: 1.0,
                max: 3.5,
            },
            Distribution::LogNormal {
                median: 2.0,
                sigma_ln: 0.3,
                min: 1.0,
                max: 4.0,
            },
        ];
        for d in ds {
            let (a, b) = d.support();
            assert!((d.quantile(0.0) - a).abs() < 1e-12 * a.abs(), "{d:?}");
            assert!((d.quantile(1.0) - b).abs() < 1e-12 * b.abs(), "{d:?}");
            let mut last = a;
            for k in 1..100 {
                let x = d.quantile(k as f64 / 100.0);
                assert!(x >= last && x <= b, "{d:?}");
                last = x;
            }
        }
        // The median of an untruncated-looking normal is its mean.
        let n = Distribution::Normal {
            mean: 2.0,
            std: 0.1,
            min: 0.0,
            max: 4.0,
        };
        assert!((n.quantile(0.5) - 2.0).abs() < 1e-12);
        let l = Distribution::LogNormal {
            median: 2.0,
            sigma_ln: 0.1,
            min: 0.5,
            max: 8.0,
        };
        assert!((l.quantile(0.5) - 2.0).abs() < 1e-12);
    }
}
