use proptest::prelude::*;
use sphale_core::particles::neighbours::*;
use sphale_core::{Domain, Vector};

/// A stand-in kernel: W = 1 − r, (1/r) dW/dr = −1/r.
fn kernel(r: f64) -> (f64, f64) {
    (1.0 - r, -1.0 / r)
}

/// The neighbours of each particle by brute force: every j ≠ i closer than `radius`, but
/// no wall–wall pairs (particles from `fluid` on are walls); fluid neighbours first.
fn brute_force<const D: usize>(
    x: &[Vector<D>],
    domain: &Domain<D>,
    radius: f64,
    fluid: usize,
) -> Vec<Vec<u32>> {
    (0..x.len())
        .map(|i| {
            let near = |j: usize| {
                j != i
                    && (i < fluid || j < fluid)
                    && domain.minimum_image(x[i] - x[j]).norm() < radius
            };
            let mut row: Vec<u32> = (0..fluid).filter(|&j| near(j)).map(|j| j as u32).collect();
            row.extend((fluid..x.len()).filter(|&j| near(j)).map(|j| j as u32));
            row
        })
        .collect()
}

fn check<const D: usize>(coords: Vec<f64>, periodic: [bool; D], radius: f64) {
    let n = coords.len() / D;
    check_with_walls(coords, periodic, radius, n);
}

fn check_with_walls<const D: usize>(
    coords: Vec<f64>,
    periodic: [bool; D],
    radius: f64,
    fluid: usize,
) {
    let domain = Domain::<D> {
        min: Vector::<D>::zeros(),
        max: Vector::<D>::repeat(1.0),
        periodic,
    };
    let x: Vec<Vector<D>> = coords
        .chunks_exact(D)
        .map(Vector::<D>::from_column_slice)
        .collect();
    let mut list = NeighbourList::<D>::default();
    list.build(&x, &domain, radius, fluid, kernel);
    verify(&list, &x, &domain, radius, fluid);
}

/// The list against brute force: every row complete, kernel values and the pair slots.
fn verify<const D: usize>(
    list: &NeighbourList<D>,
    x: &[Vector<D>],
    domain: &Domain<D>,
    radius: f64,
    fluid: usize,
) {
    let expected = brute_force(x, domain, radius, fluid);
    assert_eq!(list.len(), x.len());
    let mut total = 0;
    for (i, want) in expected.iter().enumerate() {
        // Fluid neighbours, then walls, each set complete (the order within is the
        // search's, fixed but not sorted).
        let mut fluid_part: Vec<u32> = list.fluid_neighbours(i).iter().map(|nb| nb.j).collect();
        let mut wall_part: Vec<u32> = list.wall_neighbours(i).iter().map(|nb| nb.j).collect();
        assert!(fluid_part.iter().all(|&j| (j as usize) < fluid));
        assert!(wall_part.iter().all(|&j| (j as usize) >= fluid));
        fluid_part.sort_unstable();
        wall_part.sort_unstable();
        fluid_part.extend(wall_part);
        assert_eq!(&fluid_part, want, "row {i}");
        assert_eq!(list.count(i), want.len());
        total += want.len();
        for nb in list.neighbours(i) {
            let j = nb.j as usize;
            let d = domain.minimum_image(x[i] - x[j]);
            assert!((nb.rij - d).norm() < 1e-14);
            let (w, dw) = kernel(d.norm());
            assert_eq!((nb.w, nb.grad()), (w, nb.rij * dw));
            // The same pair from j's row: exactly the negated separation and gradient.
            let back = list
                .neighbours(j)
                .iter()
                .find(|b| b.j as usize == i)
                .unwrap();
            assert_eq!((back.rij, back.grad(), back.w), (-nb.rij, -nb.grad(), nb.w));
        }
    }
    assert_eq!(list.pair_count() * 2, total);
    // A value per pair is computed at its lower member and found from both rows.
    let mut slots = PairSlots::default();
    list.fill_pairs(fluid, &mut slots, |i, nb| (i as u32, nb.j));
    for i in 0..fluid {
        let mut seen = 0;
        list.for_each_pair(i, &slots, |nb, pair, lower| {
            let i = i as u32;
            assert_eq!(lower, nb.j > i);
            assert_eq!(pair, if lower { (i, nb.j) } else { (nb.j, i) });
            seen += 1;
        });
        assert_eq!(seen, list.fluid_neighbours(i).len());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn matches_brute_force_2d(coords in prop::collection::vec(0.0f64..1.0, 2..1200), px: bool, py: bool, radius in 0.05f64..0.3) {
        let coords = coords[..coords.len() / 2 * 2].to_vec();
        check::<2>(coords, [px, py], radius);
    }
    #[test]
    fn matches_brute_force_with_walls(coords in prop::collection::vec(0.0f64..1.0, 2..1200), walls in 0usize..300, px: bool, radius in 0.05f64..0.3) {
        let coords = coords[..coords.len() / 2 * 2].to_vec();
        let fluid = (coords.len() / 2).saturating_sub(walls);
        check_with_walls::<2>(coords, [px, false], radius, fluid);
    }
    #[test]
    fn matches_brute_force_3d(coords in prop::collection::vec(0.0f64..1.0, 3..1500), px: bool, py: bool, pz: bool, radius in 0.08f64..0.4) {
        let coords = coords[..coords.len() / 3 * 3].to_vec();
        check::<3>(coords, [px, py, pz], radius);
    }
}

/// Particles moved step by step, by a random fraction of the skin or past it: the rows
/// stay exact, and the cell search is redone exactly when some particle has moved more
/// than half the skin since the last one.
fn check_moves(coords: Vec<f64>, dirs: Vec<f64>, steps: Vec<f64>, px: bool, radius: f64) {
    let domain = Domain::<2> {
        min: Vector::<2>::zeros(),
        max: Vector::<2>::repeat(1.0),
        periodic: [px, false],
    };
    let mut x: Vec<Vector<2>> = coords
        .chunks_exact(2)
        .map(Vector::<2>::from_column_slice)
        .collect();
    let fluid = x.len() - x.len() / 5;
    let mut list = NeighbourList::<2>::default();
    list.build(&x, &domain, radius, fluid, kernel);
    let (mut searched, mut searches) = (x.clone(), 1);
    let limit = (0.5 * SKIN * radius).powi(2);
    for (s, &size) in steps.iter().enumerate() {
        for (k, xk) in x.iter_mut().enumerate() {
            for d in 0..2 {
                let dir = dirs[(2 * k + d + 7 * s) % dirs.len()];
                xk[d] = (xk[d] + dir * size * radius).rem_euclid(1.0);
            }
        }
        let far = x
            .iter()
            .zip(&searched)
            .any(|(now, then)| domain.minimum_image(now - then).norm_squared() > limit);
        if far {
            (searched, searches) = (x.clone(), searches + 1);
        }
        list.build(&x, &domain, radius, fluid, kernel);
        assert_eq!(list.searches(), searches, "step {s}");
        verify(&list, &x, &domain, radius, fluid);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    #[test]
    fn moved_particles_keep_exact_rows(coords in prop::collection::vec(0.0f64..1.0, 10..1000), dirs in prop::collection::vec(-1.0f64..1.0, 1..64), steps in prop::collection::vec(0.0f64..0.03, 1..8), px: bool, radius in 0.05f64..0.3) {
        let coords = coords[..coords.len() / 2 * 2].to_vec();
        check_moves(coords, dirs, steps, px, radius);
    }
}

#[test]
fn clustered_points_with_outlier() {
    let mut coords = vec![0.5; 200];
    for (k, c) in coords.iter_mut().enumerate() {
        *c += 1e-3 * k as f64;
    }
    coords.extend([1e3, -1e3]);
    check::<2>(coords, [false, false], 0.05);
}
