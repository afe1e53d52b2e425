//! The built-in polygon library: convex shapes, letters, L/T/U shapes and polyominoes.
//!
//! Outlines are written on an integer grid and normalised once: centred on their centroid
//! and scaled to unit area, so a generator scales them by `sqrt(area)`.

/// Names and outlines (integer grid, counter-clockwise) of the library's polygons.
const OUTLINES: &[(&str, &[[f64; 2]])] = &[
    // Convex.
    ("triangle", &[[0.0, 0.0], [2.0, 0.0], [1.0, 1.8]]),
    (
        "hexagon",
        &[
            [1.0, 0.0],
            [3.0, 0.0],
            [4.0, 1.7],
            [3.0, 3.4],
            [1.0, 3.4],
            [0.0, 1.7],
        ],
    ),
    ("trapezoid", &[[0.0, 0.0], [4.0, 0.0], [3.0, 2.0], [1.0, 2.0]]),
    // Concave: L, T, U.
    (
        "L",
        &[
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [0.0, 3.0],
        ],
    ),
    (
        "T",
        &[
            [1.0, 0.0],
            [2.0, 0.0],
            [2.0, 2.0],
            [3.0, 2.0],
            [3.0, 3.0],
            [0.0, 3.0],
            [0.0, 2.0],
            [1.0, 2.0],
        ],
    ),
    (
        "U",
        &[
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 3.0],
            [2.0, 3.0],
            [2.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [0.0, 3.0],
        ],
    ),
    // Letters.
    (
        "E",
        &[
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 1.0],
            [1.0, 1.0],
            [1.0, 2.0],
            [2.0, 2.0],
            [2.0, 3.0],
            [1.0, 3.0],
            [1.0, 4.0],
            [3.0, 4.0],
            [3.0, 5.0],
            [0.0, 5.0],
        ],
    ),
    (
        "F",
        &[
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 2.0],
            [2.0, 2.0],
            [2.0, 3.0],
            [1.0, 3.0],
            [1.0, 4.0],
            [3.0, 4.0],
            [3.0, 5.0],
            [0.0, 5.0],
        ],
    ),
    (
        "H",
        &[
            [0.0, 0.0],
            [1.0, 0.0],
            [1.0, 2.0],
            [2.0, 2.0],
            [2.0, 0.0],
            [3.0, 0.0],
            [3.0, 5.0],
            [2.0, 5.0],
            [2.0, 3.0],
            [1.0, 3.0],
            [1.0, 5.0],
            [0.0, 5.0],
        ],
    ),
    (
        "C",
        &[
            [0.0, 0.0],
            [3.0, 0.0],
            [3.0, 1.0],
            [1.0, 1.0],
            [1.0, 3.0],
            [3.0, 3.0],
            [3.0, 4.0],
            [0.0, 4.0],
        ],
    ),
    // Polyominoes (tetrominoes S, J and the X pentomino; I and O are rectangles).
    (
        "S",
        &[
            [0.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [3.0, 1.0],
            [3.0, 2.0],
            [1.0, 2.0],
            [1.0, 1.0],
            [0.0, 1.0],
        ],
    ),
    (
        "J",
        &[
            [1.0, 0.0],
            [2.0, 0.0],
            [2.0, 3.0],
            [1.0, 3.0],
            [1.0, 1.0],
            [0.0, 1.0],
            [0.0, 0.0],
        ],
    ),
    (
        "X",
        &[
            [1.0, 0.0],
            [2.0, 0.0],
            [2.0, 1.0],
            [3.0, 1.0],
            [3.0, 2.0],
            [2.0, 2.0],
            [2.0, 3.0],
            [1.0, 3.0],
            [1.0, 2.0],
            [0.0, 2.0],
            [0.0, 1.0],
            [1.0, 1.0],
        ],
    ),
    ("I", &[[0.0, 0.0], [4.0, 0.0], [4.0, 1.0], [0.0, 1.0]]),
];

/// Names of the built-in polygons, in library order.
pub fn library_names() -> Vec<&'static str> {
    OUTLINES.iter().map(|(n, _)| *n).collect()
}

/// The outline of library polygon `name` (case-sensitive), centred on its centroid and scaled
/// to area 1; `None` for an unknown name.
pub fn library_polygon(name: &str) -> Option<Vec<[f64; 2]>> {
    let (_, pts) = OUTLINES.iter().find(|(n, _)| *n == name)?;
    Some(normalise(pts))
}

/// Centres `pts` on the centroid and scales them to unit area (shoelace formulas).
fn normalise(pts: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let (mut a2, mut cx, mut cy) = (0.0, 0.0, 0.0);
    for (k, p) in pts.iter().enumerate() {
        let q = pts[(k + 1) % pts.len()];
        let cross = p[0] * q[1] - q[0] * p[1];
        a2 += cross;
        cx += (p[0] + q[0]) * cross;
        cy += (p[1] + q[1]) * cross;
    }
    let area = a2 / 2.0;
    let (cx, cy) = (cx / (6.0 * area), cy / (6.0 * area));
    let k = 1.0 / area.abs().sqrt();
    pts.iter().map(|p| [(p[0] - cx) * k, (p[1] - cy) * k]).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Shape;
    use crate::geometry::ShapeGeometry;

    #[test]
    fn every_library_polygon_is_valid_with_unit_area() {
        for name in library_names() {
            let points = library_polygon(name).unwrap();
            let g = ShapeGeometry::new(&Shape::Polygon { points }).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!((g.area() - 1.0).abs() < 1e-12, "{name}: area {}", g.area());
        }
    }

    #[test]
    fn the_library_has_concave_shapes() {
        let concave = library_names()
            .into_iter()
            .filter(|n| {
                let points = library_polygon(n).unwrap();
                ShapeGeometry::new(&Shape::Polygon { points })
                    .unwrap()
                    .num_parts()
                    > 1
            })
            .count();
        assert!(concave >= 8, "{concave} concave shapes");
        assert!(library_polygon("nope").is_none());
    }
}
