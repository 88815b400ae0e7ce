//! Numbers read from JSON (input segments, reference files, what a front sends) are
//! the nearest f64 of their text, as `str::parse` gives: serde_json's default reader
//! may be one ulp off, so the workspace enables its `float_roundtrip` feature.

#[test]
fn json_numbers_read_back_to_the_same_f64() {
    for text in [
        "0.9181268442106765",
        "0.45931089285988813",
        "2.2250738585072014e-308",
        "1.7976931348623157e308",
        "5e-324",
        "0.30000000000000004",
        "-123456789.12345679",
    ] {
        let from_json: f64 = serde_json::from_str(text).unwrap();
        let parsed: f64 = text.parse().unwrap();
        assert_eq!(from_json.to_bits(), parsed.to_bits(), "{text}");
    }
}
