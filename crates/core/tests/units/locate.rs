use sphale_core::case::locate::*;

#[test]
fn keys_of_nested_arrays_of_tables() {
    let text = "a = 1\n[x]\nb = 2\n[[fluid]]\nc = 3\n[[fluid]]\nd = 4\n[[fluid.region]]\ne = 5\n";
    assert_eq!(key_at(text, 1).as_deref(), Some("a"));
    assert_eq!(key_at(text, 3).as_deref(), Some("x.b"));
    assert_eq!(key_at(text, 5).as_deref(), Some("fluid.0.c"));
    assert_eq!(key_at(text, 7).as_deref(), Some("fluid.1.d"));
    assert_eq!(key_at(text, 9).as_deref(), Some("fluid.1.region.0.e"));
    assert_eq!(line_of_key(text, "fluid.1.region.0.e"), Some(9));
    assert_eq!(line_of_key(text, "fluid.1.velocity"), Some(6));
}
