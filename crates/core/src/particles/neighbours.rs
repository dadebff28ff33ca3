//! Cell-linked-list neighbour search over the kernel support, periodic in any axes.
//!
//! Every particle keeps its own row of neighbours, each with the separation and the kernel
//! value and gradient as seen from that particle. A pair therefore appears in both rows, with
//! rij and ∇W exactly negated (IEEE subtraction and the radial kernel are symmetric), so a
//! pass that visits particle i reads one contiguous row instead of jumping through a pair
//! list. Rows are kept in chunks of consecutive particles that are filled in parallel and keep
//! their storage between stages. For quantities computed once per pair ([`PairSlots`]), each
//! fluid–fluid entry whose partner has the lower index also knows where the pair's entry in the
//! partner's row is.
//!
//! Solid-wall particles sit after the fluid ones (indices ≥ `fluid`). Wall–wall pairs are never
//! formed; a fluid particle's row lists its fluid neighbours first and its wall neighbours after,
//! so the scheme runs each kind of pair through its own flux without a branch per pair.

use crate::{Domain, Vector};
use rayon::prelude::*;

/// One neighbour j of particle i, as i sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Neighbour<const D: usize> {
    /// Separation x_i − x_j (minimum image).
    pub rij: Vector<D>,
    /// (1/r) dW/dr at r = |x_i − x_j|, so that ∇W_ij = `dw` r_ij ([`Neighbour::grad`]): a
    /// scalar rather than the vector saves a sixth of the rows' memory.
    pub dw: f64,
    /// W_ij.
    pub w: f64,
    /// Index j.
    pub j: u32,
}

impl<const D: usize> Neighbour<D> {
    /// ∇_{x_i} W(x_i − x_j): points from i towards j.
    #[inline(always)]
    pub fn grad(&self) -> Vector<D> {
        self.rij * self.dw
    }
}

/// Particles per chunk of rows: small enough that both threads get many chunks, large
/// enough that a chunk's row offsets and entries are long contiguous runs.
const CHUNK: usize = 256;

/// The rows of `CHUNK` consecutive particles.
#[derive(Debug, Default)]
struct Rows<const D: usize> {
    /// Row k of the chunk is `entries[start[k]..start[k + 1]]`.
    start: Vec<u32>,
    /// Its wall neighbours are `entries[wall[k]..start[k + 1]]`.
    wall: Vec<u32>,
    entries: Vec<Neighbour<D>>,
    /// A row's wall neighbours while it is searched.
    walls: Vec<Neighbour<D>>,
}

impl<const D: usize> Rows<D> {
    /// The fluid particles of chunk `c` (indices below `fluid`) with the entry range of their
    /// fluid neighbours.
    fn fluid_rows(
        &self,
        c: usize,
        fluid: usize,
    ) -> impl Iterator<Item = (usize, std::ops::Range<usize>)> + '_ {
        (0..self.start.len() - 1)
            .map(move |k| (c * CHUNK + k, self.start[k] as usize..self.wall[k] as usize))
            .take_while(move |&(i, _)| i < fluid)
    }
}

/// Particles sorted into cubic cells of edge ≥ the search radius.
#[derive(Debug)]
pub struct CellGrid<const D: usize> {
    origin: [f64; D],
    size: [f64; D],
    count: [usize; D],
    start: Vec<u32>,
    /// Particle indices sorted by cell (stable: ascending index within a cell).
    pub order: Vec<u32>,
    cell_of: Vec<u32>,
}

impl<const D: usize> Default for CellGrid<D> {
    fn default() -> Self {
        Self {
            origin: [0.0; D],
            size: [1.0; D],
            count: [1; D],
            start: Vec::new(),
            order: Vec::new(),
            cell_of: Vec::new(),
        }
    }
}

/// The smallest number of cells along a periodic axis: with 3 cells of edge ≥ the radius a
/// particle meets each neighbour through one image only.
pub const MIN_PERIODIC_CELLS: usize = 3;

impl<const D: usize> CellGrid<D> {
    /// Sorts `x` into cells of edge ≥ `radius` (counting sort, deterministic).
    pub fn build(&mut self, x: &[Vector<D>], domain: &Domain<D>, radius: f64) {
        let n = x.len();
        let mut lo = [f64::INFINITY; D];
        let mut hi = [f64::NEG_INFINITY; D];
        for p in x {
            for a in 0..D {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
        let mut total = 1usize;
        for a in 0..D {
            if domain.periodic[a] {
                let l = domain.max[a] - domain.min[a];
                self.origin[a] = domain.min[a];
                self.count[a] = ((l / radius).floor() as usize).max(1);
                self.size[a] = l / self.count[a] as f64;
            } else {
                let span = if n == 0 { 0.0 } else { hi[a] - lo[a] };
                self.origin[a] = if n == 0 { 0.0 } else { lo[a] };
                self.size[a] = radius;
                self.count[a] = (span / radius).floor() as usize + 1;
            }
            total = total.saturating_mul(self.count[a]);
        }
        // A few particles flung far away must not make the grid huge: coarsen open axes.
        while total > 4 * n + 64 {
            total = 1;
            for a in 0..D {
                if !domain.periodic[a] && self.count[a] > 1 {
                    self.size[a] *= 2.0;
                    self.count[a] = self.count[a].div_ceil(2);
                }
                total *= self.count[a];
            }
            if (0..D).all(|a| domain.periodic[a] || self.count[a] == 1) {
                break;
            }
        }
        let mut cell_of = std::mem::take(&mut self.cell_of);
        cell_of.clear();
        cell_of.par_extend(x.par_iter().map(|p| self.cell_index(p) as u32));
        self.cell_of = cell_of;
        self.start.clear();
        self.start.resize(total + 1, 0);
        for &c in &self.cell_of {
            self.start[c as usize + 1] += 1;
        }
        for c in 0..total {
            self.start[c + 1] += self.start[c];
        }
        let mut fill = self.start.clone();
        self.order.clear();
        self.order.resize(n, 0);
        for (p, &c) in self.cell_of.iter().enumerate() {
            self.order[fill[c as usize] as usize] = p as u32;
            fill[c as usize] += 1;
        }
    }

    fn cell_coords(&self, p: &Vector<D>) -> [usize; D] {
        let mut c = [0usize; D];
        for a in 0..D {
            let k = ((p[a] - self.origin[a]) / self.size[a]).floor();
            let m = self.count[a] as f64;
            // Periodic axes wrap (positions may sit just outside during a time step); open
            // axes cannot leave the bounding box, the clamp only guards rounding.
            c[a] = (k - m * (k / m).floor()).clamp(0.0, m - 1.0) as usize;
        }
        c
    }

    fn flatten(&self, c: &[usize; D]) -> usize {
        let mut flat = 0;
        for a in (0..D).rev() {
            flat = flat * self.count[a] + c[a];
        }
        flat
    }

    fn cell_index(&self, p: &Vector<D>) -> usize {
        self.flatten(&self.cell_coords(p))
    }

    /// Calls `f` with the flat index of each distinct cell adjacent to (or equal to) `cell`.
    fn for_each_adjacent(&self, cell: &[usize; D], periodic: &[bool; D], mut f: impl FnMut(usize)) {
        let mut offsets = [-1i64; D];
        'outer: loop {
            let mut c = [0usize; D];
            let mut valid = true;
            for a in 0..D {
                let m = self.count[a] as i64;
                let mut k = cell[a] as i64 + offsets[a];
                if periodic[a] {
                    // With fewer than 3 cells two offsets reach the same cell: visit it once.
                    if m < MIN_PERIODIC_CELLS as i64
                        && offsets[a] != 0
                        && (m == 1 || offsets[a] == 1)
                    {
                        valid = false;
                    }
                    k = k.rem_euclid(m);
                } else if k < 0 || k >= m {
                    valid = false;
                }
                c[a] = k as usize;
            }
            if valid {
                f(self.flatten(&c));
            }
            for a in 0..D {
                if offsets[a] < 1 {
                    offsets[a] += 1;
                    for o in offsets.iter_mut().take(a) {
                        *o = -1;
                    }
                    continue 'outer;
                }
            }
            break;
        }
    }

    fn particles_in(&self, cell: usize) -> &[u32] {
        &self.order[self.start[cell] as usize..self.start[cell + 1] as usize]
    }
}

/// Every particle's neighbours closer than the search radius, with kernel values.
#[derive(Debug, Default)]
pub struct NeighbourList<const D: usize> {
    rows: Vec<Rows<D>>,
    /// Per chunk and entry (i → j) with j < i, both fluid: the index of the entry (j → i) in
    /// the entries of j's chunk (unused elsewhere).
    reverse: Vec<Vec<u32>>,
    len: usize,
    grid: CellGrid<D>,
}

/// A value per fluid–fluid pair, stored at the pair's entry in the row of its lower-index
/// particle, laid out like the neighbour rows so that it is filled in parallel by chunk.
#[derive(Debug, Default)]
pub struct PairSlots<T> {
    chunks: Vec<Vec<T>>,
}

impl<const D: usize> NeighbourList<D> {
    /// Finds, for every particle, the neighbours at distance < `radius` (a wall particle lists
    /// fluid neighbours only; particles from index `fluid` on are walls), with
    /// `kernel(r)` = (W(r), (1/r) dW/dr). Along periodic axes the domain must hold at least
    /// [`MIN_PERIODIC_CELLS`] cells (checked when the case is loaded).
    pub fn build(
        &mut self,
        x: &[Vector<D>],
        domain: &Domain<D>,
        radius: f64,
        fluid: usize,
        kernel: impl Fn(f64) -> (f64, f64) + Sync,
    ) {
        let n = x.len();
        self.len = n;
        self.grid.build(x, domain, radius);
        let grid = &self.grid;
        let r2 = radius * radius;
        self.rows.resize_with(n.div_ceil(CHUNK), Rows::default);
        self.rows.par_iter_mut().enumerate().for_each(|(c, rows)| {
            let Rows {
                start,
                wall,
                entries,
                walls,
            } = rows;
            start.clear();
            wall.clear();
            entries.clear();
            start.push(0);
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                let xi = x[i];
                // A wall particle's row holds fluid neighbours only.
                let last = if i < fluid { n } else { fluid };
                walls.clear();
                grid.for_each_adjacent(&grid.cell_coords(&xi), &domain.periodic, |cell| {
                    for &j in grid.particles_in(cell) {
                        let ju = j as usize;
                        if ju == i || ju >= last {
                            continue;
                        }
                        let rij = domain.minimum_image(xi - x[ju]);
                        let d2 = rij.norm_squared();
                        if d2 < r2 {
                            let (w, dw) = kernel(d2.sqrt());
                            let nb = Neighbour { rij, dw, w, j };
                            if ju < fluid {
                                entries.push(nb);
                            } else {
                                walls.push(nb);
                            }
                        }
                    }
                });
                wall.push(entries.len() as u32);
                entries.extend_from_slice(walls);
                start.push(entries.len() as u32);
            }
        });
        self.index_reverse(fluid);
    }

    /// Finds, for each fluid–fluid entry (i → j) with j < i, the entry (j → i) in j's row.
    fn index_reverse(&mut self, fluid: usize) {
        self.reverse.resize_with(self.rows.len(), Vec::new);
        let rows = &self.rows;
        self.reverse
            .par_iter_mut()
            .zip(rows.par_iter())
            .enumerate()
            .for_each(|(c, (reverse, chunk))| {
                reverse.clear();
                reverse.resize(chunk.entries.len(), u32::MAX);
                for (i, row) in chunk.fluid_rows(c, fluid) {
                    for (slot, nb) in reverse[row.clone()].iter_mut().zip(&chunk.entries[row]) {
                        let j = nb.j as usize;
                        if j < i {
                            let (other, m) = (&rows[j / CHUNK], j % CHUNK);
                            let start = other.start[m] as usize;
                            let found = other.entries[start..other.wall[m] as usize]
                                .iter()
                                .position(|back| back.j as usize == i)
                                .expect("a pair is in both rows");
                            *slot = (start + found) as u32;
                        }
                    }
                }
            });
    }

    /// Computes `value(i, nb)` once per fluid–fluid pair, from the row of its lower-index
    /// particle i (entries with j > i), into `slots`.
    pub fn fill_pairs<T: Copy + Default + Send + Sync>(
        &self,
        fluid: usize,
        slots: &mut PairSlots<T>,
        value: impl Fn(usize, &Neighbour<D>) -> T + Sync,
    ) {
        slots.chunks.resize_with(self.rows.len(), Vec::new);
        slots
            .chunks
            .par_iter_mut()
            .zip(self.rows.par_iter())
            .enumerate()
            .for_each(|(c, (out, chunk))| {
                out.clear();
                out.resize(chunk.entries.len(), T::default());
                for (i, row) in chunk.fluid_rows(c, fluid) {
                    for (slot, nb) in out[row.clone()].iter_mut().zip(&chunk.entries[row]) {
                        if nb.j as usize > i {
                            *slot = value(i, nb);
                        }
                    }
                }
            });
    }

    /// Visits the fluid neighbours of fluid particle `i` with the value of their pair in
    /// `slots` and whether `i` is the pair's lower-index member (the value was computed from
    /// its row).
    #[inline]
    pub fn for_each_pair<T: Copy>(
        &self,
        i: usize,
        slots: &PairSlots<T>,
        mut f: impl FnMut(&Neighbour<D>, T, bool),
    ) {
        let (c, k) = (i / CHUNK, i % CHUNK);
        let chunk = &self.rows[c];
        let (from, to) = (chunk.start[k] as usize, chunk.wall[k] as usize);
        let (own, reverse) = (&slots.chunks[c], &self.reverse[c]);
        for e in from..to {
            let nb = &chunk.entries[e];
            let j = nb.j as usize;
            if j > i {
                f(nb, own[e], true);
            } else {
                f(nb, slots.chunks[j / CHUNK][reverse[e] as usize], false);
            }
        }
    }

    #[inline]
    fn row(&self, i: usize) -> (&Rows<D>, usize) {
        (&self.rows[i / CHUNK], i % CHUNK)
    }

    /// Number of particles indexed.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no particle is indexed.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The cell order of the last build (for memory-locality reordering).
    pub fn cell_order(&self) -> &[u32] {
        &self.grid.order
    }

    /// All neighbours of `i`: fluid ones first, then walls.
    #[inline]
    pub fn neighbours(&self, i: usize) -> &[Neighbour<D>] {
        let (r, k) = self.row(i);
        &r.entries[r.start[k] as usize..r.start[k + 1] as usize]
    }

    /// The fluid neighbours of `i`.
    #[inline]
    pub fn fluid_neighbours(&self, i: usize) -> &[Neighbour<D>] {
        let (r, k) = self.row(i);
        &r.entries[r.start[k] as usize..r.wall[k] as usize]
    }

    /// The wall neighbours of fluid particle `i` (none for a wall particle).
    #[inline]
    pub fn wall_neighbours(&self, i: usize) -> &[Neighbour<D>] {
        let (r, k) = self.row(i);
        &r.entries[r.wall[k] as usize..r.start[k + 1] as usize]
    }

    /// Number of neighbours of `i`.
    pub fn count(&self, i: usize) -> usize {
        self.neighbours(i).len()
    }

    /// Number of interacting pairs (each appears in two rows).
    pub fn pair_count(&self) -> usize {
        self.rows.iter().map(|r| r.entries.len()).sum::<usize>() / 2
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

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
        let expected = brute_force(&x, &domain, radius, fluid);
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

    #[test]
    fn clustered_points_with_outlier() {
        let mut coords = vec![0.5; 200];
        for (k, c) in coords.iter_mut().enumerate() {
            *c += 1e-3 * k as f64;
        }
        coords.extend([1e3, -1e3]);
        check::<2>(coords, [false, false], 0.05);
    }
}
