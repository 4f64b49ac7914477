//! Purge trees: the order in which the convex pieces of an obstacle are purged into each
//! other, into a disk, or into the workspace boundary.

use super::*;
use petgraph::graph::{NodeIndex, UnGraph};
use petgraph::visit::{Bfs, EdgeRef};

#[derive(Clone, Debug)]
pub(super) struct Piece {
    pub(super) points: Vec<Point>,
    pub(super) lo: Point,
    pub(super) hi: Point,
    pub(super) planes: Vec<HalfPlane>,
}

impl Piece {
    pub(super) fn new(points: Vec<Point>) -> Piece {
        let (lo, hi) = bbox(&points);
        let planes = edge_planes(&points, 0.0);
        Piece {
            points,
            lo,
            hi,
            planes,
        }
    }
}

/// What a piece's purge does.
#[derive(Clone, Copy, Debug)]
pub(super) enum Role {
    /// Purged into the piece `parent` across its own edge `edge`.
    Child { parent: usize, edge: usize },
    /// Becomes a disk (the last piece of an obstacle that does not touch `∂W`).
    Disk,
    /// Merged into side `side` of `W` across its edge `edge`; `blocked[0]` (`[1]`) says that the
    /// edge before (after) it is shared with a piece still present at that time.
    Boundary {
        edge: usize,
        side: usize,
        blocked: [bool; 2],
    },
}

/// Roles of the pieces of a tree and their purge order.
pub(super) type Plan = (Vec<Role>, Vec<usize>);

pub struct Tree {
    pub(super) pieces: Vec<Piece>,
    pub(super) roles: Vec<Role>,
    /// Purge order (leaves first).
    pub(super) order: Vec<usize>,
    /// Side of `W` each edge of each piece lies on.
    pub(super) walls: Vec<Vec<Option<usize>>>,
}

impl Tree {
    /// Number of convex pieces.
    #[cfg(test)]
    pub fn piece_count(&self) -> usize {
        self.pieces.len()
    }
}

/// Which convex pieces of an obstacle share an edge: an undirected petgraph graph, node `i` for
/// piece `i`, an edge per shared edge weighted by the index of that edge in each of the two
/// pieces (lower node first).
pub(super) struct Adjacency {
    graph: UnGraph<(), (usize, usize)>,
}

impl Adjacency {
    /// Pieces `i` and `j` share an edge when an edge of one runs along an edge of the other in
    /// the opposite direction, the ends within `tol` of each other.
    pub(super) fn new(pieces: &[Piece], tol: f64) -> Adjacency {
        let m = pieces.len();
        let mut graph = UnGraph::with_capacity(m, m);
        let nodes: Vec<NodeIndex> = (0..m).map(|_| graph.add_node(())).collect();
        for i in 0..m {
            let pi = &pieces[i].points;
            for j in i + 1..m {
                let pj = &pieces[j].points;
                for ki in 0..pi.len() {
                    let (a, b) = (pi[ki], pi[(ki + 1) % pi.len()]);
                    for kj in 0..pj.len() {
                        let (c, d) = (pj[kj], pj[(kj + 1) % pj.len()]);
                        if a.dist(d) <= tol && b.dist(c) <= tol {
                            graph.add_edge(nodes[i], nodes[j], (ki, kj));
                        }
                    }
                }
            }
        }
        Adjacency { graph }
    }

    /// Number of pieces.
    pub(super) fn len(&self) -> usize {
        self.graph.node_count()
    }

    /// The pieces in the order petgraph's breadth-first search from `root` visits them.
    pub(super) fn bfs_order(&self, root: usize) -> Vec<usize> {
        let mut bfs = Bfs::new(&self.graph, NodeIndex::new(root));
        let mut out = Vec::with_capacity(self.len());
        while let Some(n) = bfs.next(&self.graph) {
            out.push(n.index());
        }
        out
    }

    /// All pieces are connected by shared edges.
    pub(super) fn connected(&self) -> bool {
        petgraph::algo::connected_components(&self.graph) <= 1
    }

    /// The pieces sharing an edge with piece `i`, as `(neighbour, index of the shared edge in
    /// piece i)`, by neighbour then edge (the order of the purge plans).
    pub(super) fn neighbours(&self, i: usize) -> Vec<(usize, usize)> {
        let n = NodeIndex::new(i);
        let mut out: Vec<(usize, usize)> = self
            .graph
            .edges(n)
            .map(|e| {
                let (lo, hi) = (e.source().index(), e.target().index());
                let (a, b) = (lo.min(hi), lo.max(hi));
                let (ka, kb) = *e.weight();
                if a == i {
                    (b, ka)
                } else {
                    (a, kb)
                }
            })
            .collect();
        out.sort_unstable();
        out
    }
}

pub(super) fn build_tree(
    poly: &Polygon,
    wplanes: &[HalfPlane],
    tol_wall: f64,
    scale: f64,
) -> Result<Tree, DiffeoError> {
    // contact with ∂W
    let ring = &poly.points;
    let n = ring.len();
    let on_wall: Vec<bool> = (0..n)
        .map(|i| wall_side(ring[i], ring[(i + 1) % n], wplanes, tol_wall).is_some())
        .collect();
    if on_wall.iter().all(|&b| b) {
        return Err(DiffeoError::Unsupported(
            "an obstacle covers the whole workspace".to_string(),
        ));
    }
    let runs = (0..n)
        .filter(|&i| on_wall[i] && !on_wall[(i + n - 1) % n])
        .count();
    if runs > 1 {
        return Err(DiffeoError::Unsupported(format!(
            "an obstacle touches the workspace boundary in {runs} separate places, which \
             disconnects the freespace (pass the workspace of one component)"
        )));
    }
    let touches = on_wall.iter().any(|&b| b);
    let valid = |raw: &[Vec<Point>]| {
        let area: f64 = raw.iter().map(|p| signed_area(p)).sum();
        !raw.is_empty()
            && raw.iter().all(|p| {
                let k = p.len();
                k >= 3 && (0..k).all(|i| !is_reflex(p[(i + k - 1) % k], p[i], p[(i + 1) % k]))
            })
            && (area - poly.area()).abs() <= 1e-9 * poly.area().max(1.0)
    };
    // Both decompositions; the one whose purges are better conditioned wins (cut first on ties).
    let mut best: Option<(f64, Tree)> = None;
    let candidates = [
        purge_pieces(ring, wplanes, tol_wall),
        Some(convex_pieces(poly)),
    ];
    for raw in candidates.into_iter().flatten() {
        if !valid(&raw) {
            continue;
        }
        if let Some((q, tree)) = plan_tree(raw, touches, wplanes, tol_wall, scale) {
            if best.as_ref().is_none_or(|b| q > b.0 + 1e-9) {
                best = Some((q, tree));
            }
        }
    }
    match best {
        Some((_, tree)) => Ok(tree),
        None => Err(DiffeoError::Unsupported(
            "an obstacle could not be split into convex pieces connected by shared edges"
                .to_string(),
        )),
    }
}

/// The purge tree of an obstacle cut into convex `raw` pieces, with its conditioning (the
/// smallest [`purge_quality`] of its purges); `None` if the pieces are not connected by shared
/// edges.
pub fn plan_tree(
    raw: Vec<Vec<Point>>,
    touches: bool,
    wplanes: &[HalfPlane],
    tol_wall: f64,
    scale: f64,
) -> Option<(f64, Tree)> {
    let pieces: Vec<Piece> = raw.into_iter().map(Piece::new).collect();
    let walls: Vec<Vec<Option<usize>>> = pieces
        .iter()
        .map(|p| {
            let k = p.points.len();
            (0..k)
                .map(|i| wall_side(p.points[i], p.points[(i + 1) % k], wplanes, tol_wall))
                .collect()
        })
        .collect();
    let adj = Adjacency::new(&pieces, 1e-9 * scale);
    let edge_len = |i: usize, k: usize| {
        let p = &pieces[i].points;
        p[k].dist(p[(k + 1) % p.len()])
    };
    let on_wall = |p: Point| wplanes.iter().any(|h| h.value(p).abs() <= tol_wall);
    let quality = |i: usize, k: usize| purge_quality(&pieces[i].points, k, &on_wall);
    let plan_quality = |roles: &[Role]| {
        roles
            .iter()
            .enumerate()
            .map(|(i, r)| role_quality(&pieces[i].points, *r, &quality, i))
            .fold(std::f64::consts::PI, f64::min)
    };
    let plan = if touches {
        boundary_plan(&adj, &walls, &edge_len, &quality).or_else(|| {
            // the piece with the longest edge on ∂W is merged, the others hang from it
            let mut best: Option<(f64, usize, usize, usize)> = None;
            for (i, w) in walls.iter().enumerate() {
                for (k, side) in w.iter().enumerate() {
                    if let Some(s) = side {
                        if best.is_none_or(|b| edge_len(i, k) > b.0) {
                            best = Some((edge_len(i, k), i, k, *s));
                        }
                    }
                }
            }
            let (_, root, edge, side) = best?;
            let role = Role::Boundary {
                edge,
                side,
                blocked: [false, false],
            };
            tree_plan(&adj, root, role)
        })
    } else {
        // the root whose tree purges best (the largest on ties)
        let mut best: Option<(f64, f64, Plan)> = None;
        for (root, piece) in pieces.iter().enumerate() {
            if let Some(plan) = tree_plan(&adj, root, Role::Disk) {
                let q = plan_quality(&plan.0);
                let area = signed_area(&piece.points);
                if best
                    .as_ref()
                    .is_none_or(|b| q > b.0 + 1e-9 || (q > b.0 - 1e-9 && area > b.1))
                {
                    best = Some((q, area, plan));
                }
            }
        }
        best.map(|b| b.2)
    };
    let (roles, order) = plan?;
    let q = plan_quality(&roles);
    Some((
        q,
        Tree {
            pieces,
            roles,
            order,
            walls,
        },
    ))
}

/// [`purge_quality`] of one piece's removal: across its edge for a child, at the free ends of
/// the edges it shares with pieces still present for a merge.
pub(super) fn role_quality(
    points: &[Point],
    role: Role,
    quality: &dyn Fn(usize, usize) -> f64,
    i: usize,
) -> f64 {
    let n = points.len();
    match role {
        Role::Child { edge, .. } => quality(i, edge),
        Role::Disk => std::f64::consts::PI,
        Role::Boundary { edge, blocked, .. } => {
            let mut q = std::f64::consts::PI;
            if blocked[0] {
                q = q.min(quality(i, (edge + n - 1) % n));
            }
            if blocked[1] {
                q = q.min(quality(i, (edge + 1) % n));
            }
            q
        }
    }
}

/// Breadth-first tree from `root` (petgraph's [`Bfs`]): every other piece is the child of the
/// neighbour that discovered it (its neighbour visited first), purged into it, deepest first.
pub(super) fn tree_plan(
    adj: &Adjacency,
    root: usize,
    root_role: Role,
) -> Option<(Vec<Role>, Vec<usize>)> {
    let m = adj.len();
    if root >= m || !adj.connected() {
        return None;
    }
    let visit = adj.bfs_order(root);
    let mut rank = vec![usize::MAX; m];
    for (k, &i) in visit.iter().enumerate() {
        rank[i] = k;
    }
    let mut roles = vec![root_role; m];
    let mut depth = vec![0usize; m];
    for &j in visit.iter().skip(1) {
        let (parent, edge) = adj
            .neighbours(j)
            .into_iter()
            .min_by_key(|(i, _)| rank[*i])?;
        depth[j] = depth[parent] + 1;
        roles[j] = Role::Child { parent, edge };
    }
    let mut order: Vec<usize> = (0..m).collect();
    order.sort_by(|&a, &b| depth[b].cmp(&depth[a]).then(a.cmp(&b)));
    Some((roles, order))
}

/// Purge plan for an obstacle touching `∂W`, in which *every* piece with an edge on `∂W` is
/// merged into the boundary (so no piece is pushed across `∂W`): repeatedly, a piece without
/// an edge on `∂W` that has a single remaining neighbour is purged into it; when there is none,
/// a piece with an edge on `∂W` and at most one remaining neighbour, sharing an edge next to its
/// merge edge, is merged into the boundary (the one with the shortest merge edge first). `None`
/// if that gets stuck.
pub(super) fn boundary_plan(
    adj: &Adjacency,
    walls: &[Vec<Option<usize>>],
    edge_len: &dyn Fn(usize, usize) -> f64,
    quality: &dyn Fn(usize, usize) -> f64,
) -> Option<(Vec<Role>, Vec<usize>)> {
    let m = adj.len();
    let mut present = vec![true; m];
    let mut roles = vec![Role::Disk; m];
    let mut order = Vec::with_capacity(m);
    let good = |q: f64| q >= GOOD_PURGE;
    while order.len() < m {
        let neighbours = |i: usize, present: &[bool]| -> Vec<(usize, usize)> {
            adj.neighbours(i)
                .into_iter()
                .filter(|(j, _)| present[*j])
                .collect()
        };
        let leaf = (0..m).find(|&i| {
            present[i] && walls[i].iter().all(Option::is_none) && neighbours(i, &present).len() == 1
        });
        if let Some(i) = leaf {
            let (parent, edge) = neighbours(i, &present)[0];
            roles[i] = Role::Child { parent, edge };
            present[i] = false;
            order.push(i);
            continue;
        }
        // (quality, merge edge length, piece, role)
        let mut best: Option<(f64, f64, usize, Role)> = None;
        for i in (0..m).filter(|&i| present[i]) {
            let nb = neighbours(i, &present);
            if nb.len() > 1 {
                continue;
            }
            let np = walls[i].len();
            let mut piece_best: Option<(f64, f64, Role)> = None;
            for (k, side) in walls[i].iter().enumerate() {
                let Some(side) = *side else { continue };
                let (prev, next) = ((k + np - 1) % np, (k + 1) % np);
                if nb.iter().any(|(_, e)| *e != prev && *e != next) {
                    continue;
                }
                let blocked = [
                    nb.iter().any(|(_, e)| *e == prev),
                    nb.iter().any(|(_, e)| *e == next),
                ];
                let mut q = std::f64::consts::PI;
                if blocked[0] {
                    q = q.min(quality(i, prev));
                }
                if blocked[1] {
                    q = q.min(quality(i, next));
                }
                let len = edge_len(i, k);
                // well conditioned first, then the longest edge (the best conditioned if none)
                let better = piece_best.is_none_or(|b| match (good(q), good(b.0)) {
                    (true, true) => len > b.1,
                    (x, y) if x != y => x,
                    _ => q > b.0,
                });
                if better {
                    piece_best = Some((
                        q,
                        len,
                        Role::Boundary {
                            edge: k,
                            side,
                            blocked,
                        },
                    ));
                }
            }
            if let Some((q, len, role)) = piece_best {
                // well conditioned first, then the shortest merge edge
                let better = best.is_none_or(|b| match (good(q), good(b.0)) {
                    (true, true) => len < b.1,
                    (x, y) if x != y => x,
                    _ => q > b.0 || (q >= b.0 && len < b.1),
                });
                if better {
                    best = Some((q, len, i, role));
                }
            }
        }
        let (_, _, i, role) = best?;
        roles[i] = role;
        present[i] = false;
        order.push(i);
    }
    Some((roles, order))
}
