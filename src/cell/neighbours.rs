//! Neighbour relations derived from geometry, and the placement predicates built on them
//! (support, adjacency, the two-finger gripper rule).
//!
//! Two components are neighbours in direction ±x/±y/±z when a face of one touches the
//! opposite face of the other (within [`TOUCH_TOLERANCE`]) and the two faces overlap with
//! positive area. Faces are bucketed by their quantised coordinate and paired by a sweep
//! over the second axis, so the cost grows with the number of touching pairs rather than
//! with n².

use super::product::{ComponentId, Product, TOUCH_TOLERANCE, overlap_1d};
use serde::Serialize;
use std::collections::{BTreeSet, HashMap, HashSet};

/// A direction along one of the product axes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Direction {
    /// Towards larger x.
    PosX,
    /// Towards smaller x.
    NegX,
    /// Towards larger y.
    PosY,
    /// Towards smaller y.
    NegY,
    /// Up.
    PosZ,
    /// Down: the bottom neighbours.
    NegZ,
}

impl Direction {
    /// All six, in the order `+x -x +y -y +z -z`.
    pub const ALL: [Direction; 6] = [
        Direction::PosX,
        Direction::NegX,
        Direction::PosY,
        Direction::NegY,
        Direction::PosZ,
        Direction::NegZ,
    ];

    fn index(self) -> usize {
        self as usize
    }

    /// The direction along `axis` (0 = x, 1 = y, 2 = z), positive or negative.
    pub fn along(axis: usize, positive: bool) -> Direction {
        Direction::ALL[2 * axis + usize::from(!positive)]
    }
}

/// The neighbours of every component in each of the six directions, sorted by id.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct Neighbours {
    lists: Vec<[Vec<ComponentId>; 6]>,
}

/// Quantised face coordinate: faces within the tolerance land in the same or adjacent keys.
fn face_key(coord: f64) -> i64 {
    (coord / TOUCH_TOLERANCE).floor() as i64
}

impl Neighbours {
    /// Derive the neighbour relation of a product from its geometry.
    pub fn of(product: &Product) -> Neighbours {
        let comps = product.components();
        let mut lists: Vec<[Vec<ComponentId>; 6]> = vec![Default::default(); comps.len()];
        for axis in 0..3 {
            // faces looking towards +axis (at max) and towards -axis (at min)
            let mut upper_faces: HashMap<i64, Vec<usize>> = HashMap::new();
            let mut lower_faces: HashMap<i64, Vec<usize>> = HashMap::new();
            for (i, c) in comps.iter().enumerate() {
                upper_faces
                    .entry(face_key(c.max()[axis]))
                    .or_default()
                    .push(i);
                lower_faces
                    .entry(face_key(c.min[axis]))
                    .or_default()
                    .push(i);
            }
            let mut keys: Vec<&i64> = upper_faces.keys().collect();
            keys.sort();
            for &key in keys {
                let below = &upper_faces[&key];
                let above: Vec<usize> = (key - 1..=key + 1)
                    .filter_map(|k| lower_faces.get(&k))
                    .flatten()
                    .copied()
                    .collect();
                for (lo, hi) in touching_pairs(product, axis, below, &above) {
                    lists[lo][Direction::along(axis, true).index()].push(ComponentId(hi as u32));
                    lists[hi][Direction::along(axis, false).index()].push(ComponentId(lo as u32));
                }
            }
        }
        for l in &mut lists {
            for d in l.iter_mut() {
                d.sort();
                d.dedup();
            }
        }
        Neighbours { lists }
    }

    /// The neighbours of `id` in direction `dir`.
    pub fn get(&self, id: ComponentId, dir: Direction) -> &[ComponentId] {
        &self.lists[id.index()][dir.index()]
    }

    /// The bottom (−z) neighbours: what must be placed before `id` can be.
    pub fn bottom(&self, id: ComponentId) -> &[ComponentId] {
        self.get(id, Direction::NegZ)
    }

    /// The top (+z) neighbours.
    pub fn top(&self, id: ComponentId) -> &[ComponentId] {
        self.get(id, Direction::PosZ)
    }

    /// All neighbours of `id` in any direction, sorted, without repetition.
    pub fn all(&self, id: ComponentId) -> Vec<ComponentId> {
        let set: BTreeSet<ComponentId> = self.lists[id.index()].iter().flatten().copied().collect();
        set.into_iter().collect()
    }

    /// The number of components covered.
    pub fn len(&self) -> usize {
        self.lists.len()
    }

    /// Whether no components are covered.
    pub fn is_empty(&self) -> bool {
        self.lists.is_empty()
    }

    /// The number of touching pairs (each pair counted once).
    pub fn pair_count(&self) -> usize {
        self.lists
            .iter()
            .map(|l| l[0].len() + l[2].len() + l[4].len())
            .sum()
    }
}

/// Pairs (below, above) along `axis` whose faces meet and overlap with positive area: sweep
/// over the second axis, test the third.
fn touching_pairs(
    product: &Product,
    axis: usize,
    below: &[usize],
    above: &[usize],
) -> Vec<(usize, usize)> {
    let comps = product.components();
    let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
    // events sorted by start on axis b: (start, is_above, index)
    let mut events: Vec<(f64, bool, usize)> = below
        .iter()
        .map(|&i| (comps[i].min[b], false, i))
        .chain(above.iter().map(|&i| (comps[i].min[b], true, i)))
        .collect();
    events.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)).then(x.2.cmp(&y.2)));
    let mut active: [Vec<usize>; 2] = [Vec::new(), Vec::new()];
    let mut pairs = Vec::new();
    for (start, is_above, i) in events {
        for list in active.iter_mut() {
            list.retain(|&j| comps[j].max()[b] > start + TOUCH_TOLERANCE);
        }
        for &j in &active[usize::from(!is_above)] {
            let (lo, hi) = if is_above { (j, i) } else { (i, j) };
            let (p, q) = (&comps[lo], &comps[hi]);
            if lo != hi
                && (p.max()[axis] - q.min[axis]).abs() <= TOUCH_TOLERANCE
                && overlap_1d(p, q, b) > TOUCH_TOLERANCE
                && overlap_1d(p, q, c) > TOUCH_TOLERANCE
            {
                pairs.push((lo, hi));
            }
        }
        active[usize::from(is_above)].push(i);
    }
    pairs
}

/// The O(n²) definition of the neighbour relation, for tests of [`Neighbours::of`].
pub fn neighbours_brute_force(product: &Product) -> Neighbours {
    let comps = product.components();
    let mut lists: Vec<[Vec<ComponentId>; 6]> = vec![Default::default(); comps.len()];
    for (i, p) in comps.iter().enumerate() {
        for (j, q) in comps.iter().enumerate() {
            for axis in 0..3 {
                let (b, c) = ((axis + 1) % 3, (axis + 2) % 3);
                if i != j
                    && (p.max()[axis] - q.min[axis]).abs() <= TOUCH_TOLERANCE
                    && overlap_1d(p, q, b) > TOUCH_TOLERANCE
                    && overlap_1d(p, q, c) > TOUCH_TOLERANCE
                {
                    lists[i][Direction::along(axis, true).index()].push(ComponentId(j as u32));
                    lists[j][Direction::along(axis, false).index()].push(ComponentId(i as u32));
                }
            }
        }
    }
    for l in &mut lists {
        for d in l.iter_mut() {
            d.sort();
            d.dedup();
        }
    }
    Neighbours { lists }
}

/// Which components are placed: the placement predicates take any such set.
pub trait PlacedSet {
    /// Whether `id` is placed.
    fn is_placed(&self, id: ComponentId) -> bool;
    /// Whether nothing is placed yet (the first step is exempt from the adjacency rule).
    fn nothing_placed(&self) -> bool;
}

impl PlacedSet for [bool] {
    fn is_placed(&self, id: ComponentId) -> bool {
        self.get(id.index()).copied().unwrap_or(false)
    }
    fn nothing_placed(&self) -> bool {
        !self.iter().any(|&b| b)
    }
}

impl PlacedSet for Vec<bool> {
    fn is_placed(&self, id: ComponentId) -> bool {
        self.as_slice().is_placed(id)
    }
    fn nothing_placed(&self) -> bool {
        self.as_slice().nothing_placed()
    }
}

impl PlacedSet for BTreeSet<ComponentId> {
    fn is_placed(&self, id: ComponentId) -> bool {
        self.contains(&id)
    }
    fn nothing_placed(&self) -> bool {
        self.is_empty()
    }
}

impl PlacedSet for HashSet<ComponentId> {
    fn is_placed(&self, id: ComponentId) -> bool {
        self.contains(&id)
    }
    fn nothing_placed(&self) -> bool {
        self.is_empty()
    }
}

/// Basic knowledge (level 1): `id` can be placed only when all its bottom neighbours are.
pub fn supported<P: PlacedSet + ?Sized>(n: &Neighbours, placed: &P, id: ComponentId) -> bool {
    n.bottom(id).iter().all(|&b| placed.is_placed(b))
}

/// The adjacency rule: after the first component, `id` must touch an already placed one.
pub fn adjacent_to_placed<P: PlacedSet + ?Sized>(
    n: &Neighbours,
    placed: &P,
    id: ComponentId,
) -> bool {
    placed.nothing_placed()
        || Direction::ALL
            .iter()
            .any(|&d| n.get(id, d).iter().any(|&m| placed.is_placed(m)))
}

/// The gripper rule: the robot's two-finger gripper can place `id` only if, for the x axis
/// or for the y axis, neither side along that axis has a placed neighbour. When this is
/// false the human operator places the component (a manual step).
pub fn gripper_can_place<P: PlacedSet + ?Sized>(
    n: &Neighbours,
    placed: &P,
    id: ComponentId,
) -> bool {
    let free = |pos: Direction, neg: Direction| {
        !n.get(id, pos)
            .iter()
            .chain(n.get(id, neg))
            .any(|&m| placed.is_placed(m))
    };
    free(Direction::PosX, Direction::NegX) || free(Direction::PosY, Direction::NegY)
}
