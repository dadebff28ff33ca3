//! Cell-linked-list neighbour search over the kernel support, periodic in any axes, with
//! Verlet-style candidate lists.
//!
//! Every particle keeps its own row of neighbours, each with the separation and the kernel
//! value and gradient as seen from that particle. A pair therefore appears in both rows, with
//! rij and ∇W exactly negated (IEEE subtraction and the radial kernel are symmetric), so a
//! pass that visits particle i reads one contiguous row instead of jumping through a pair
//! list. Rows are kept in chunks of consecutive particles that are filled in parallel and keep
//! their storage between stages. For quantities computed once per pair ([`PairSlots`]), each
//! fluid–fluid entry holds the pair's slot in the lower-index particle's chunk, numbered once
//! per cell search so that both rows read the value with one lookup.
//!
//! The cell search is the costly part (nine cells of candidates for about two and a half times
//! fewer neighbours in 2D), while a particle moves a fiftieth of a spacing a step. So the search
//! collects candidates within a radius a skin larger, and every stage filters its rows from
//! them; a new search is made only once some particle has moved half the skin (Verlet 1967).
//!
//! Solid-wall particles sit after the fluid ones (indices ≥ `fluid`). Wall–wall pairs are never
//! formed; a fluid particle's row lists its fluid neighbours first and its wall neighbours after,
//! so the scheme runs each kind of pair through its own flux without a branch per pair.

use crate::{Domain, Vector};
use rayon::prelude::*;
use std::borrow::Cow;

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
    /// For a fluid–fluid pair, its value's place in the [`PairSlots`] of the chunk of its
    /// lower-index member (this chunk if j > i, j's otherwise; u32::MAX for a pair with a
    /// wall). It fills the padding after `j`, so it costs no memory.
    slot: u32,
}

impl<const D: usize> Neighbour<D> {
    /// ∇_{x_i} W(x_i − x_j): points from i towards j.
    #[inline(always)]
    pub fn grad(&self) -> Vector<D> {
        self.rij * self.dw
    }
}

/// Particles per chunk of rows: small enough that both threads get many chunks, large
/// enough that a chunk's row offsets and entries are long contiguous runs. The passes over
/// rows hand rayon one chunk per task (`with_max_len`): its default splitting leaves a few
/// large leaves, and where fluid rows and cheap wall rows share a pass one thread idled
/// through the end of it (per-thread samples 58/42 % in the pair-flux pass).
pub(crate) const CHUNK: usize = 256;

/// The skin of the candidate lists as a fraction of the search radius. Candidates are the
/// particles within (1 + SKIN) × radius at the last cell search; they stay valid until some
/// particle has moved half the skin, which after an impact is still several steps (a particle
/// moves ≲ 0.02 Δx a step at the step rule's Courant number). A thicker skin searches less
/// often but filters more candidates every stage.
pub const SKIN: f64 = 0.1;

/// The rows of `CHUNK` consecutive particles.
#[derive(Debug)]
struct Rows<T> {
    /// Row k of the chunk is `entries[start[k]..start[k + 1]]`.
    start: Vec<u32>,
    /// `parts[k] = [upper, wall]`: its wall neighbours are `entries[wall..start[k + 1]]`, and
    /// its fluid ones, sorted by index, below the row's particle `entries[start[k]..upper]` and
    /// above it `entries[upper..wall]` (in a wall row, which no pass splits, upper = start[k]).
    parts: Vec<[u32; 2]>,
    entries: Vec<T>,
    /// A row's wall neighbours while it is searched.
    walls: Vec<T>,
}

impl<T> Default for Rows<T> {
    fn default() -> Self {
        Self {
            start: Vec::new(),
            parts: Vec::new(),
            entries: Vec::new(),
            walls: Vec::new(),
        }
    }
}

impl<T> Rows<T> {
    fn clear(&mut self) {
        self.start.clear();
        self.parts.clear();
        self.entries.clear();
        self.start.push(0);
    }

    /// Closes the row being filled: its fluid entries are in, those from `upper` on above the
    /// row's particle, and `walls` are appended.
    fn end_row(&mut self, upper: usize)
    where
        T: Copy,
    {
        self.parts.push([upper as u32, self.entries.len() as u32]);
        self.entries.extend_from_slice(&self.walls);
        self.walls.clear();
        self.start.push(self.entries.len() as u32);
    }

    /// The fluid particles of chunk `c` (indices below `fluid`) with the entry ranges of their
    /// fluid neighbours below and above them.
    fn fluid_rows(
        &self,
        c: usize,
        fluid: usize,
    ) -> impl Iterator<Item = (usize, std::ops::Range<usize>, std::ops::Range<usize>)> + '_ {
        (0..self.start.len() - 1)
            .map(move |k| {
                let (from, [upper, to]) = (self.start[k], self.parts[k]);
                (
                    c * CHUNK + k,
                    from as usize..upper as usize,
                    upper as usize..to as usize,
                )
            })
            .take_while(move |&(i, ..)| i < fluid)
    }
}

/// Gives back a chunk vector's spare storage beyond a 32nd of its length. Grown by doubling,
/// the chunks' vectors would keep up to twice what they hold for the rest of the run (the rows
/// are 40 % of the memory); trimmed, they grow again only if a 64th is not enough, which a
/// chunk's neighbour count rarely changes by from one stage to the next.
fn trim<T>(v: &mut Vec<T>) {
    let len = v.len();
    if v.capacity() > len + len / 32 {
        v.shrink_to(len + len / 64);
    }
}

/// The candidate neighbours of every particle (indices within the skinned radius at the last
/// cell search, laid out like the rows) and the positions of that search.
#[derive(Debug, Default)]
struct Candidates<const D: usize> {
    rows: Vec<Rows<u32>>,
    /// Pair slots are numbered per chunk over its upper fluid–fluid candidates (i → j, j > i),
    /// the same numbers until the next search, whether the pair is a neighbour now or not: a
    /// row is sorted, so its lower candidates begin its fluid part and its upper ones end it,
    /// and the slot of upper entry e of row k is e − `offset[k][0]`. A [`PairSlots`] then has
    /// gaps (the candidates farther than the radius now, a sixth in 2D) but every row finds a
    /// pair's value with one lookup and no entry has to wait for its partner's row.
    offset: Vec<Vec<[u32; 2]>>,
    /// Per chunk, its number of upper candidates: the length of its [`PairSlots`].
    slots: Vec<usize>,
    /// Per chunk, for its lower fluid–fluid candidates (i → j, j < i) in order, the slot of
    /// (j → i) in j's chunk (the candidates are symmetric, as the search is): lower entry e of
    /// row k at `link[e − offset[k][1]]`.
    link: Vec<Vec<u32>>,
    x: Vec<Vector<D>>,
    /// The search radius they serve (the candidates reach (1 + SKIN) times it).
    radius: f64,
    fluid: usize,
}

impl<const D: usize> Candidates<D> {
    /// Whether every pair closer than `radius` in `x` is still a candidate: no particle has
    /// moved more than half the skin since the search, so no pair has closed by more than the
    /// skin.
    fn cover(&self, x: &[Vector<D>], domain: &Domain<D>, radius: f64, fluid: usize) -> bool {
        if x.len() != self.x.len() || fluid != self.fluid || radius != self.radius {
            return false;
        }
        let limit = (0.5 * SKIN * radius).powi(2);
        x.par_iter()
            .zip(self.x.par_iter())
            .all(|(now, then)| domain.minimum_image(now - then).norm_squared() <= limit)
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
    rows: Vec<Rows<Neighbour<D>>>,
    len: usize,
    candidates: Candidates<D>,
    grid: CellGrid<D>,
    searches: u64,
}

/// The inputs of the last cell search, from which it can be redone exactly: borrowed from the
/// list to be written, owned when read back.
#[derive(Clone, Debug, PartialEq)]
pub struct LastSearch<'a, const D: usize> {
    /// Positions searched (mirror-wall ghosts included).
    pub x: Cow<'a, [Vector<D>]>,
    /// The search radius (the candidates reach (1 + SKIN) times it).
    pub radius: f64,
    /// Particles below this index were fluid.
    pub fluid: usize,
    /// Searches made up to and including it.
    pub searches: u64,
}

/// A value per fluid–fluid pair, stored with the chunk of its lower-index particle in the
/// order of that particle's row, so that it is filled in parallel by chunk.
#[derive(Debug, Default)]
pub struct PairSlots<T> {
    chunks: Vec<Vec<T>>,
}

impl<const D: usize> NeighbourList<D> {
    /// Finds, for every particle, the neighbours at distance < `radius` (a wall particle lists
    /// fluid neighbours only; particles from index `fluid` on are walls), with
    /// `kernel(r)` = (W(r), (1/r) dW/dr). Along periodic axes the domain must hold at least
    /// [`MIN_PERIODIC_CELLS`] cells (checked when the case is loaded). The neighbours are
    /// filtered from the candidate lists, which a cell search renews only when some particle
    /// has moved half their skin (the count of searches is [`NeighbourList::searches`]).
    pub fn build(
        &mut self,
        x: &[Vector<D>],
        domain: &Domain<D>,
        radius: f64,
        fluid: usize,
        kernel: impl Fn(f64) -> (f64, f64) + Sync,
    ) {
        self.len = x.len();
        if !self.candidates.cover(x, domain, radius, fluid) {
            self.search(x, domain, radius, fluid);
        }
        // Without periodic axes a separation is its own minimum image: that filter is compiled
        // without the per-axis tests (−1.6 % of a dam-break step's instructions).
        if domain.has_periodic_axis() {
            self.filter(x, radius, fluid, |d| domain.minimum_image(d), kernel);
        } else {
            self.filter(x, radius, fluid, |d| d, kernel);
        }
    }

    /// The rows of [`NeighbourList::build`] from the candidates, `image` giving the minimum
    /// image of a separation.
    fn filter(
        &mut self,
        x: &[Vector<D>],
        radius: f64,
        fluid: usize,
        image: impl Fn(Vector<D>) -> Vector<D> + Sync,
        kernel: impl Fn(f64) -> (f64, f64) + Sync,
    ) {
        let n = x.len();
        let r2 = radius * radius;
        let chunks = n.div_ceil(CHUNK);
        self.rows.resize_with(chunks, Rows::default);
        let near = &self.candidates;
        // Rows by filtering the candidates, each fluid–fluid entry with its pair's slot as
        // the search numbered it.
        self.rows
            .par_iter_mut()
            .zip(
                near.rows
                    .par_iter()
                    .zip(near.link.par_iter())
                    .zip(near.offset.par_iter()),
            )
            .enumerate()
            .with_max_len(1)
            .for_each(|(c, (rows, ((cand, link), offset)))| {
                rows.clear();
                // A first fill reserves for every candidate and is trimmed after, instead of
                // growing by doubling: the blocks that doubling leaves behind fragment the heap
                // (at a million particles the resident peak varied by 30 MB between runs).
                if rows.entries.capacity() == 0 {
                    rows.entries.reserve_exact(cand.entries.len());
                }
                // j as a neighbour of the particle at xi, if it is within the radius.
                let near = |xi: Vector<D>, j: u32| {
                    let rij = image(xi - x[j as usize]);
                    let d2 = rij.norm_squared();
                    (d2 < r2).then(|| {
                        let (w, dw) = kernel(d2.sqrt());
                        Neighbour {
                            rij,
                            dw,
                            w,
                            j,
                            slot: u32::MAX,
                        }
                    })
                };
                for (k, i) in (c * CHUNK..((c + 1) * CHUNK).min(n)).enumerate() {
                    let xi = x[i];
                    let (from, [above, wall], to) = (
                        cand.start[k] as usize,
                        cand.parts[k].map(|e| e as usize),
                        cand.start[k + 1] as usize,
                    );
                    let [upper, lower] = offset[k].map(|o| o as usize);
                    // The lower fluid candidates, the upper ones and the walls each in a loop of
                    // their own: a test per entry of which part it is in mispredicted about
                    // three times a row (cachegrind's branch model), the candidates' distance
                    // test beside it. A wall row has no lower candidates and no slots.
                    for (e, &j) in (from..).zip(&cand.entries[from..above]) {
                        if let Some(mut nb) = near(xi, j) {
                            nb.slot = link[e - lower];
                            rows.entries.push(nb);
                        }
                    }
                    let split = rows.entries.len();
                    for (e, &j) in (above..).zip(&cand.entries[above..wall]) {
                        if let Some(mut nb) = near(xi, j) {
                            if i < fluid {
                                nb.slot = (e - upper) as u32;
                            }
                            rows.entries.push(nb);
                        }
                    }
                    for &j in &cand.entries[wall..to] {
                        if let Some(nb) = near(xi, j) {
                            rows.walls.push(nb);
                        }
                    }
                    rows.end_row(split);
                }
                trim(&mut rows.entries);
            });
    }

    /// The cell search for the candidate lists: every j within (1 + SKIN) `radius` of i.
    fn search(&mut self, x: &[Vector<D>], domain: &Domain<D>, radius: f64, fluid: usize) {
        let n = x.len();
        let reach = (1.0 + SKIN) * radius;
        self.grid.build(x, domain, reach);
        self.searches += 1;
        let grid = &self.grid;
        let r2 = reach * reach;
        let candidates = &mut self.candidates;
        let chunks = n.div_ceil(CHUNK);
        candidates.rows.resize_with(chunks, Rows::default);
        candidates.offset.resize_with(chunks, Vec::new);
        candidates.slots.resize(chunks, 0);
        candidates
            .rows
            .par_iter_mut()
            .zip(candidates.offset.par_iter_mut())
            .zip(candidates.slots.par_iter_mut())
            .enumerate()
            .with_max_len(1)
            .for_each(|(c, ((rows, offset), slots))| {
                rows.clear();
                offset.clear();
                *slots = 0;
                let mut lower = 0;
                for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                    let xi = x[i];
                    // A wall particle's row holds fluid neighbours only.
                    let last = if i < fluid { n } else { fluid };
                    grid.for_each_adjacent(&grid.cell_coords(&xi), &domain.periodic, |cell| {
                        for &j in grid.particles_in(cell) {
                            let ju = j as usize;
                            if ju == i || ju >= last {
                                continue;
                            }
                            if domain.minimum_image(xi - x[ju]).norm_squared() < r2 {
                                if ju < fluid {
                                    rows.entries.push(j);
                                } else {
                                    rows.walls.push(j);
                                }
                            }
                        }
                    });
                    // By index: the stages then read x in memory order (particles are kept in
                    // cell order), and a pair's back entry is found by bisection.
                    let row = *rows.start.last().expect("rows start at 0") as usize;
                    rows.entries[row..].sort_unstable();
                    rows.walls.sort_unstable();
                    // Where the lower and upper candidates' numbers start (a wall row has none).
                    let first = if i < fluid {
                        row + rows.entries[row..].partition_point(|&j| (j as usize) < i)
                    } else {
                        row
                    };
                    let end = if i < fluid { rows.entries.len() } else { row };
                    offset.push([(first - *slots) as u32, (row - lower) as u32]);
                    *slots += end - first;
                    lower += first - row;
                    rows.end_row(first);
                }
                trim(&mut rows.entries);
            });
        // The slot of each lower fluid–fluid candidate's pair, from its place in the partner's
        // row: found once per cell search, so that every stage reads it directly.
        candidates.link.resize_with(chunks, Vec::new);
        let (rows, offset) = (&candidates.rows, &candidates.offset);
        candidates
            .link
            .par_iter_mut()
            .zip(rows.par_iter())
            .enumerate()
            .with_max_len(1)
            .for_each(|(c, (link, chunk))| {
                link.clear();
                for (i, below, _) in chunk.fluid_rows(c, fluid) {
                    for &j in &chunk.entries[below] {
                        let (owner, m) = (j as usize / CHUNK, j as usize % CHUNK);
                        let other = &rows[owner];
                        let start = other.start[m] as usize;
                        let found = other.entries[start..other.parts[m][1] as usize]
                            .binary_search(&(i as u32))
                            .expect("a candidate pair is in both rows");
                        link.push((start + found) as u32 - offset[owner][m][0]);
                    }
                }
                trim(link);
            });
        candidates.x.clear();
        candidates.x.extend_from_slice(x);
        (candidates.radius, candidates.fluid) = (radius, fluid);
    }

    /// Computes `value(i, nb)` once per fluid–fluid pair, from the row of its lower-index
    /// particle i (entries with j > i), into `slots` (whose gaps, the candidates that are not
    /// neighbours now, keep whatever they held: no row reads them).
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
            .with_max_len(1)
            .for_each(|(c, (out, chunk))| {
                out.resize(self.candidates.slots[c], T::default());
                for (i, _, above) in chunk.fluid_rows(c, fluid) {
                    for nb in &chunk.entries[above] {
                        out[nb.slot as usize] = value(i, nb);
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
        let (from, [upper, to]) = (chunk.start[k] as usize, chunk.parts[k].map(|e| e as usize));
        // Below i the pair's value is in its partner's chunk, above it in i's own.
        for nb in &chunk.entries[from..upper] {
            f(
                nb,
                slots.chunks[nb.j as usize / CHUNK][nb.slot as usize],
                false,
            );
        }
        let own = &slots.chunks[c];
        for nb in &chunk.entries[upper..to] {
            f(nb, own[nb.slot as usize], true);
        }
    }

    /// What the candidate lists were made from (None before the first search or after
    /// [`NeighbourList::forget_candidates`]): the search is deterministic, so redoing it from
    /// this ([`NeighbourList::restore_search`]) gives the same candidates, row order and cell
    /// order, which a restarted run needs to continue bit for bit.
    pub fn last_search(&self) -> Option<LastSearch<'_, D>> {
        let c = &self.candidates;
        (!c.x.is_empty()).then(|| LastSearch {
            x: Cow::Borrowed(&c.x),
            radius: c.radius,
            fluid: c.fluid,
            searches: self.searches,
        })
    }

    /// Redoes the cell search recorded in `last` (see [`NeighbourList::last_search`]).
    pub fn restore_search(&mut self, last: &LastSearch<'_, D>, domain: &Domain<D>) {
        self.search(&last.x, domain, last.radius, last.fluid);
        self.searches = last.searches;
    }

    /// Makes the next [`NeighbourList::build`] search afresh, as if no candidates were kept
    /// (the rows' order, and so the order of every sum over them, follows the last search).
    pub fn forget_candidates(&mut self) {
        self.candidates.x.clear();
    }

    /// How many cell searches have renewed the candidate lists so far.
    pub fn searches(&self) -> u64 {
        self.searches
    }

    #[inline]
    fn row(&self, i: usize) -> (&Rows<Neighbour<D>>, usize) {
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
        &r.entries[r.start[k] as usize..r.parts[k][1] as usize]
    }

    /// The wall neighbours of fluid particle `i` (none for a wall particle).
    #[inline]
    pub fn wall_neighbours(&self, i: usize) -> &[Neighbour<D>] {
        let (r, k) = self.row(i);
        &r.entries[r.parts[k][1] as usize..r.start[k + 1] as usize]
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
