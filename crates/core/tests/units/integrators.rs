use sphale_core::Vector;
use sphale_core::time::integrators::*;

/// dy/dt = −y (mass variable): the observed orders are 1, 2, 3.
#[test]
fn orders_of_accuracy() {
    for (integrator, order) in [
        (Integrator::ForwardEuler, 1.0),
        (Integrator::SspRk2, 2.0),
        (Integrator::SspRk3, 3.0),
    ] {
        let mut errors = Vec::new();
        for n in [40, 80] {
            let dt = 1.0 / n as f64;
            let mut u = State::<1> {
                x: vec![Vector::<1>::zeros()],
                omega: vec![1.0],
                mass: vec![1.0],
                momentum: vec![Vector::<1>::zeros()],
                partial: Vec::new(),
            };
            let mut stage = State::default();
            let mut rates = Rates::<1>::default();
            rates.resize(1, false);
            let f = |s: &State<1>, r: &mut Rates<1>| r.mass[0] = -s.mass[0];
            for _ in 0..n {
                f(&u, &mut rates);
                integrator.step(&mut u, &mut stage, &mut rates, dt, f);
            }
            errors.push((u.mass[0] - (-1.0f64).exp()).abs());
        }
        let observed = (errors[0] / errors[1]).log2();
        assert!(
            (observed - order).abs() < 0.15,
            "{integrator:?}: order {observed}"
        );
    }
}
