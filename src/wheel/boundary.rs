//! The outer boundary of the built-in wheel's cross-section and the modes' motion on it, for
//! the unbaffled radiation model (boundary elements, `crate::radiation::wheel_bem`).
//!
//! The cross-section is meshed with 8-node quadrilaterals ([`Mesh`]). An element edge that
//! belongs to one element only lies on the boundary; the boundary edges are chained into one
//! closed loop (the bore, both faces, the tread and the flange: the whole surface that the
//! air touches, revolved about the axis). The loop lists the FE nodes of the boundary edges
//! in order, corner and mid-side nodes alternating, so that edge `k` is the nodes
//! `2k, 2k + 1, 2k + 2` (the last edge closes on node 0) and the displacement along it is the
//! element's quadratic interpolation of those three nodes.
//!
//! Per mode the loop carries the radial and axial displacement (U_r, U_z) of each node per
//! unit (mass-normalised) modal coordinate, at θ = 0, with the sign the wheel model chose for
//! the mode's contact and face data (the larger contact component positive), so that the
//! boundary-element and baffled far fields of a mode agree in phase. The circumferential
//! displacement is tangential to every surface of revolution and does not radiate.

use super::fe::Mesh;

/// Corner pairs of the four edges of an 8-node quadrilateral and their mid-side node (node
/// order of [`Mesh`]: corners 0-3 counter-clockwise, then the mid-sides of 0-1, 1-2, 2-3, 3-0).
const EDGES: [(usize, usize, usize); 4] = [(0, 1, 4), (1, 2, 5), (2, 3, 6), (3, 0, 7)];

/// The cross-section's outer boundary and the kept modes' displacements on it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WheelBoundary {
    /// Boundary nodes (r, z), m, one closed loop counter-clockwise in the (r, z) plane (the
    /// body on the left), no repeated closing node, corner and mid-side FE nodes alternating
    /// and starting on a corner (module doc). z as in the cross-section: from the flange back
    /// towards the field side.
    pub nodes: Vec<[f64; 2]>,
    /// Index of each boundary node in the FE mesh.
    pub mesh_nodes: Vec<usize>,
    /// Axial position of the plane of the radiating field-side face, m: the z of the
    /// field-side face at its outer radius (the rim's field-side face, where the modes that
    /// radiate most have their largest motion). The baffled face model puts the face in the
    /// plane y = 0; the boundary-element model puts this plane there, so that the two far
    /// fields share their phase reference.
    pub face_z: f64,
    /// Per kept mode (the order of `WheelModel::modes`), the displacement (U_r, U_z) at
    /// every boundary node per unit modal coordinate, 1/√kg, at θ = 0 (for a sin(nθ)
    /// partner: at its antinode θ = π/2n, the same values as its cos member).
    pub shapes: Vec<Vec<[f64; 2]>>,
}

impl WheelBoundary {
    /// The boundary of `mesh` with no modes yet; `face_z` as in [`WheelBoundary::face_z`].
    /// Errors (a text for the model's warnings) if the boundary is not one closed loop
    /// (e.g. a section whose rectangles touch only at a corner, or with a hole).
    pub fn from_mesh(mesh: &Mesh, face_z: f64) -> Result<WheelBoundary, String> {
        let mesh_nodes = outer_loop(mesh)?;
        Ok(WheelBoundary {
            nodes: mesh_nodes.iter().map(|&a| mesh.nodes[a]).collect(),
            mesh_nodes,
            face_z,
            shapes: Vec::new(),
        })
    }

    /// Appends a mode's shape from FE nodal displacements `shape[node] = [U, V, W]`, each
    /// component mapped through `value` (the wheel model's sign and round-off cleaning).
    pub fn push_mode(&mut self, shape: &[[f64; 3]], value: impl Fn(f64) -> f64) {
        self.shapes.push(
            self.mesh_nodes
                .iter()
                .map(|&a| [value(shape[a][0]), value(shape[a][2])])
                .collect(),
        );
    }

    /// Keeps the shapes whose `keep` entry is true (the same filter as the modes'); entries
    /// missing from `keep` count as kept.
    pub fn retain_modes(&mut self, keep: &[bool]) {
        let mut k = 0;
        self.shapes.retain(|_| {
            let kept = keep.get(k).copied().unwrap_or(true);
            k += 1;
            kept
        });
    }

    /// Number of boundary edges (quadratic three-node pieces), `nodes.len() / 2`.
    pub fn edges(&self) -> usize {
        self.nodes.len() / 2
    }
}

/// The boundary edges of a quadrilateral mesh chained into one counter-clockwise loop of FE
/// node indices (corner, mid-side, corner, ...), starting at the corner with the smallest r
/// (then the smallest z).
pub fn outer_loop(mesh: &Mesh) -> Result<Vec<usize>, String> {
    // Count every edge by its corner pair; the boundary edges occur once.
    let mut edges: Vec<(usize, usize, usize)> = mesh
        .elements
        .iter()
        .flat_map(|e| EDGES.map(|(a, b, m)| (e[a], e[b], e[m])))
        .collect();
    let key = |&(a, b, _): &(usize, usize, usize)| (a.min(b), a.max(b));
    edges.sort_by_key(key);
    let mut boundary: Vec<(usize, usize, usize)> = Vec::new();
    let mut i = 0;
    while i < edges.len() {
        let mut j = i + 1;
        while j < edges.len() && key(&edges[j]) == key(&edges[i]) {
            j += 1;
        }
        if j - i == 1 {
            boundary.push(edges[i]);
        }
        i = j;
    }
    if boundary.is_empty() {
        return Err("the cross-section mesh has no boundary edges".into());
    }
    // Boundary edges at every corner node (two on a simple closed boundary).
    let mut at: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
    for (k, &(a, b, _)) in boundary.iter().enumerate() {
        at.entry(a).or_default().push(k);
        at.entry(b).or_default().push(k);
    }
    if let Some((node, list)) = at.iter().find(|(_, list)| list.len() != 2) {
        return Err(format!(
            "the cross-section boundary is not a simple loop: {} boundary edges meet at \
             node ({:.4}, {:.4}) m",
            list.len(),
            mesh.nodes[*node][0],
            mesh.nodes[*node][1]
        ));
    }
    let start = *at
        .keys()
        .min_by(|&&a, &&b| {
            let (pa, pb) = (mesh.nodes[a], mesh.nodes[b]);
            pa[0].total_cmp(&pb[0]).then(pa[1].total_cmp(&pb[1]))
        })
        .ok_or("the cross-section boundary is empty")?;
    let mut chain = Vec::with_capacity(2 * boundary.len());
    let mut used = vec![false; boundary.len()];
    let mut node = start;
    let mut previous = usize::MAX;
    while let Some(&k) = at[&node].iter().find(|&&k| k != previous && !used[k]) {
        used[k] = true;
        let (a, b, m) = boundary[k];
        chain.push(node);
        chain.push(m);
        node = if a == node { b } else { a };
        previous = k;
        if node == start {
            break;
        }
    }
    if used.iter().any(|u| !u) {
        return Err(format!(
            "the cross-section boundary has more than one loop ({} of {} boundary edges on \
             the outer one): a hole or separate parts",
            used.iter().filter(|&&u| u).count(),
            boundary.len()
        ));
    }
    // Counter-clockwise in (r, z): positive signed area (shoelace).
    let area: f64 = (0..chain.len())
        .map(|i| {
            let (p, q) = (
                mesh.nodes[chain[i]],
                mesh.nodes[chain[(i + 1) % chain.len()]],
            );
            p[0] * q[1] - q[0] * p[1]
        })
        .sum();
    if area < 0.0 {
        // Reverse the direction but keep the start corner first: corner, mid, ... stays.
        chain[1..].reverse();
    }
    Ok(chain)
}

#[cfg(test)]
mod tests {
    use super::super::fe::Rect;
    use super::*;

    /// Reference: an L-shaped section of two rectangles meshed with one 8-node element per
    /// 0.1 m: its boundary is the 6-cornered polygon, perimeter 1.0 m (by hand: 0.2 + 0.1 +
    /// 0.1 + 0.2 + 0.1 + 0.3), traversed counter-clockwise, corner and mid-side nodes alternating. Exact
    /// (coordinates of a structured mesh), tolerance 1e-12 m.
    #[test]
    fn l_section_boundary_is_one_counter_clockwise_loop() {
        let rects = [
            Rect {
                r_min: 0.1,
                r_max: 0.3,
                z_min: 0.0,
                z_max: 0.1,
            },
            Rect {
                r_min: 0.1,
                r_max: 0.2,
                z_min: 0.1,
                z_max: 0.3,
            },
        ];
        let mesh = Mesh::structured(&rects, [0.1, 0.1], &[], &[]);
        let boundary = WheelBoundary::from_mesh(&mesh, 0.3).expect("one loop");
        let n = boundary.nodes.len();
        // 10 boundary edges of 0.1 m: 20 nodes.
        assert_eq!(n, 20);
        assert_eq!(boundary.edges(), 10);
        let perimeter: f64 = (0..n)
            .map(|i| {
                let (p, q) = (boundary.nodes[i], boundary.nodes[(i + 1) % n]);
                (p[0] - q[0]).hypot(p[1] - q[1])
            })
            .sum();
        assert!((perimeter - 1.0).abs() < 1e-12, "{perimeter}");
        assert_eq!(boundary.nodes[0], [0.1, 0.0]);
        // Counter-clockwise from the bottom-left corner: along z = 0 first.
        assert!((boundary.nodes[1][0] - 0.15).abs() < 1e-12 && boundary.nodes[1][1] == 0.0);
        // Mid-side nodes sit half-way between their corners.
        for k in 0..boundary.edges() {
            let (a, m, b) = (
                boundary.nodes[2 * k],
                boundary.nodes[2 * k + 1],
                boundary.nodes[(2 * k + 2) % n],
            );
            assert!((0.5 * (a[0] + b[0]) - m[0]).abs() < 1e-12);
            assert!((0.5 * (a[1] + b[1]) - m[1]).abs() < 1e-12);
        }
    }

    /// Two rectangles touching only at a corner have no simple boundary loop.
    #[test]
    fn corner_contact_is_rejected() {
        let rects = [
            Rect {
                r_min: 0.1,
                r_max: 0.2,
                z_min: 0.0,
                z_max: 0.1,
            },
            Rect {
                r_min: 0.2,
                r_max: 0.3,
                z_min: 0.1,
                z_max: 0.2,
            },
        ];
        let mesh = Mesh::structured(&rects, [0.1, 0.1], &[], &[]);
        assert!(WheelBoundary::from_mesh(&mesh, 0.2).is_err());
    }

    /// The built-in wheel's boundary shapes stay aligned with its modes and carry the modes'
    /// sign: the case-study section (problems/paper-r220-freight.toml) on a 20 mm mesh,
    /// n = 0, 1 left out by `lowest_nodal_diameters = 2`; at every field-side face node the
    /// boundary's U_z equals the face profile W(r) exactly (same FE value, same sign); a sin
    /// partner gets its cos member's shape.
    #[test]
    fn built_in_shapes_follow_the_modes_and_their_sign() {
        let loaded = crate::problem::LoadedProblem::case_study().expect("case study");
        let mut input = loaded.problem.wheel.clone();
        input.mesh.element_size = 0.02;
        input.mesh.max_nodal_diameters = 3;
        let wheel = crate::wheel::WheelModel::built_in(&input, 1500.0, &[]).expect("modes");
        let b = wheel.boundary.as_ref().expect("boundary");
        assert_eq!(b.shapes.len(), wheel.modes.len());
        assert!(wheel.modes.iter().all(|m| m.nodal_diameters >= 2));
        assert!((b.face_z - input.geometry.rim_width).abs() < 1e-12);
        for (mode, shape) in wheel.modes.iter().zip(&b.shapes) {
            let mut compared = 0;
            for (r, w) in mode.face.radii.iter().zip(&mode.face.axial) {
                // The face node at this radius is the boundary node with the largest z.
                let node = (0..b.nodes.len())
                    .filter(|&i| (b.nodes[i][0] - r).abs() < 1e-12)
                    .max_by(|&i, &j| b.nodes[i][1].total_cmp(&b.nodes[j][1]));
                if let Some(i) = node {
                    assert_eq!(shape[i][1], *w, "r = {r}");
                    compared += 1;
                }
            }
            assert!(compared >= 3);
        }
        let partnered = wheel.with_partners(|k, _| k == 0);
        let pb = partnered.boundary.as_ref().expect("boundary");
        assert_eq!(pb.shapes.len(), partnered.modes.len());
        assert_eq!(partnered.modes[1].member, crate::wheel::PairMember::Sin);
        assert_eq!(pb.shapes[1], pb.shapes[0]);
        assert_eq!(&pb.shapes[2..], &b.shapes[1..]);
    }
}
