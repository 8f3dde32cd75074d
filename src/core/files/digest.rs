//! The input digest of a committed study: FNV-1a (64 bit), printed as `fnv1a64:<16 hex>`.
//! Not cryptographic: it tells a result computed from other inputs from a current one.

/// The digest of the sources that compute the committed studies (the model crate and this
/// one outside their tests, the pipeline's writers of their files, and the lock file;
/// `build.rs`): part of every study's digest, so
/// that a record made by other code is stale.
pub const SOURCE_DIGEST: &str = env!("PIEZOWING_SOURCE_DIGEST");

/// FNV-1a (64 bit) of `text`.
pub fn fnv1a64(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

#[cfg(test)]
mod tests {
    use super::fnv1a64;

    #[test]
    fn matches_the_published_test_vectors() {
        // FNV-1a 64-bit of "" and "a" (the reference values of the algorithm's authors).
        assert_eq!(fnv1a64(""), "fnv1a64:cbf29ce484222325");
        assert_eq!(fnv1a64("a"), "fnv1a64:af63dc4c8601ec8c");
    }
}
