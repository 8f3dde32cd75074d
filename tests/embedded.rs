//! The parameter files embedded in the binary (an installed `piezowing` runs anywhere) are the
//! committed ones in `data/params/`.

use piezowing_core::inputs::source::EMBEDDED;

#[test]
fn embedded_files_equal_the_data_folder() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/params");
    assert!(!EMBEDDED.is_empty());
    for (name, text) in EMBEDDED {
        assert_eq!(
            std::fs::read_to_string(dir.join(name)).unwrap(),
            *text,
            "{name}"
        );
    }
}
