//! Contour lines of a field on a regular grid (marching squares), joined
//! into polylines so that each can carry a label.

/// A field on a grid: `value(i, j)` at x index `i`, y index `j`; `None`
/// where there is no value (the cell is left out of every contour).
pub struct Field<'a> {
    /// x coordinates (length nx).
    pub xs: &'a [f64],
    /// y coordinates (length ny).
    pub ys: &'a [f64],
    /// Row-major values: index `i * ny + j`.
    pub values: &'a [Option<f64>],
}

impl Field<'_> {
    fn at(&self, i: usize, j: usize) -> Option<f64> {
        self.values[i * self.ys.len() + j]
    }
}

/// An edge of the grid, where a contour crosses: the lower-left node and
/// whether the edge runs along x (`true`) or along y.
type EdgeId = (usize, usize, bool);

/// The polylines where the field equals `level`.
pub fn contour(f: &Field<'_>, level: f64) -> Vec<Vec<(f64, f64)>> {
    let (nx, ny) = (f.xs.len(), f.ys.len());
    if nx < 2 || ny < 2 {
        return Vec::new();
    }
    // Where the level crosses an edge, by linear interpolation.
    let cross = |e: EdgeId| -> (f64, f64) {
        let (i, j, along_x) = e;
        let (i2, j2) = if along_x { (i + 1, j) } else { (i, j + 1) };
        let (a, b) = (f.at(i, j).unwrap_or(level), f.at(i2, j2).unwrap_or(level));
        let s = if (b - a).abs() > 0.0 {
            ((level - a) / (b - a)).clamp(0.0, 1.0)
        } else {
            0.5
        };
        (
            f.xs[i] + s * (f.xs[i2] - f.xs[i]),
            f.ys[j] + s * (f.ys[j2] - f.ys[j]),
        )
    };
    let mut segments: Vec<(EdgeId, EdgeId)> = Vec::new();
    for i in 0..nx - 1 {
        for j in 0..ny - 1 {
            let (Some(v00), Some(v10), Some(v11), Some(v01)) = (
                f.at(i, j),
                f.at(i + 1, j),
                f.at(i + 1, j + 1),
                f.at(i, j + 1),
            ) else {
                continue;
            };
            // Corners counter-clockwise from the lower left; edges between them.
            let above = [v00 >= level, v10 >= level, v11 >= level, v01 >= level];
            let edges: [EdgeId; 4] = [
                (i, j, true),
                (i + 1, j, false),
                (i, j + 1, true),
                (i, j, false),
            ];
            let crossed: Vec<EdgeId> = (0..4)
                .filter(|&k| above[k] != above[(k + 1) % 4])
                .map(|k| edges[k])
                .collect();
            match crossed.len() {
                2 => segments.push((crossed[0], crossed[1])),
                4 => {
                    // A saddle: decide by the centre value.
                    let centre = 0.25 * (v00 + v10 + v11 + v01) >= level;
                    if centre == above[0] {
                        segments.push((edges[0], edges[1]));
                        segments.push((edges[2], edges[3]));
                    } else {
                        segments.push((edges[0], edges[3]));
                        segments.push((edges[1], edges[2]));
                    }
                }
                _ => {}
            }
        }
    }
    // Join segments that share an edge into polylines.
    let mut by_edge: std::collections::HashMap<EdgeId, Vec<usize>> =
        std::collections::HashMap::new();
    for (k, (a, b)) in segments.iter().enumerate() {
        by_edge.entry(*a).or_default().push(k);
        by_edge.entry(*b).or_default().push(k);
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    for start in 0..segments.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let mut chain: std::collections::VecDeque<EdgeId> =
            [segments[start].0, segments[start].1].into_iter().collect();
        // Extend at the back, then at the front.
        for front in [false, true] {
            loop {
                let end = if front {
                    chain[0]
                } else {
                    chain[chain.len() - 1]
                };
                let next = by_edge
                    .get(&end)
                    .and_then(|ks| ks.iter().copied().find(|&k| !used[k]));
                let Some(k) = next else { break };
                used[k] = true;
                let (a, b) = segments[k];
                let other = if a == end { b } else { a };
                if front {
                    chain.push_front(other);
                } else {
                    chain.push_back(other);
                }
            }
        }
        lines.push(chain.into_iter().map(cross).collect());
    }
    lines
}

/// About `n` round contour levels strictly inside [lo, hi].
pub fn levels(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    // Also empty when either bound is NaN.
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return Vec::new();
    }
    let step = super::plot::nice_step((hi - lo) / n.max(1) as f64);
    // Integer multiples of the step, so that the levels are round numbers.
    let first = (lo / step).floor() as i64;
    let last = (hi / step).ceil() as i64;
    (first..=last)
        .map(|k| k as f64 * step)
        .filter(|v| *v > lo && *v < hi)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plane_has_straight_contours_where_expected() {
        // Source: by hand. f = x + y on [0, 2]²; the level 2 is the line x + y = 2.
        let xs = [0.0, 1.0, 2.0];
        let ys = [0.0, 1.0, 2.0];
        let values: Vec<Option<f64>> = (0..3)
            .flat_map(|i| (0..3).map(move |j| Some(xs[i] + ys[j])))
            .collect();
        let f = Field {
            xs: &xs,
            ys: &ys,
            values: &values,
        };
        let lines = contour(&f, 1.5);
        assert_eq!(lines.len(), 1, "{lines:?}");
        for (x, y) in &lines[0] {
            assert!((x + y - 1.5).abs() < 1e-12);
        }
        assert_eq!(lines[0].len(), 4);
    }

    #[test]
    fn missing_cells_are_left_out() {
        let xs = [0.0, 1.0];
        let ys = [0.0, 1.0];
        let values = vec![Some(0.0), None, Some(1.0), Some(1.0)];
        let f = Field {
            xs: &xs,
            ys: &ys,
            values: &values,
        };
        assert!(contour(&f, 0.5).is_empty());
    }

    #[test]
    fn levels_are_round() {
        assert_eq!(levels(3.1, 5.0, 4), vec![3.5, 4.0, 4.5]);
    }
}
