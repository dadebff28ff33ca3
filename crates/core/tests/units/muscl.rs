use sphale_core::flux::*;

#[test]
fn limiters_are_exact_for_linear_data_and_vanish_at_extrema() {
    for l in [Minmod::limit, VanLeer::limit] {
        assert_eq!(l(0.3, 0.3), 0.3);
        assert_eq!(l(-0.3, 0.2), 0.0);
    }
    assert_eq!(limited_slope::<VanLeer>(1.0, 1.0), 0.5);
    assert_eq!(limited_slope::<FirstOrder>(1.0, 1.0), 0.0);
    assert_eq!(Minmod::limit(0.1, 0.5), 0.1);
    assert!((VanLeer::limit(0.1, 0.5) - 2.0 * 0.05 / 0.6).abs() < 1e-15);
}
