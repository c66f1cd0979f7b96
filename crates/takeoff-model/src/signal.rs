//! Small signal tools shared by the model and the analysis of measured forces.

/// The passive (impact) peak of a vertical force sampled uniformly from
/// touch-down: the first maximum after which the force drops by at least 2%
/// of that maximum before rising again. Returns (index of the peak, index of
/// the trough after it), or `None` when the force rises to its active peak
/// without such a dip.
pub fn passive_phase(fy: &[f64]) -> Option<(usize, usize)> {
    let mut peak = 0usize;
    let mut i = 1;
    while i < fy.len() {
        if fy[i] > fy[peak] {
            peak = i;
        } else if fy[peak] > 0.0 && fy[i] < 0.98 * fy[peak] {
            // A dip: walk to the trough.
            let mut trough = i;
            while trough + 1 < fy.len() && fy[trough + 1] <= fy[trough] {
                trough += 1;
            }
            if trough + 1 >= fy.len() {
                // The force only fell until the end of the window: no second rise.
                return None;
            }
            return Some((peak, trough));
        }
        i += 1;
    }
    None
}

/// Golden-section search for the maximum of a unimodal `f` on [a, b] to an
/// interval width `tol`. Returns (argmax, max).
pub fn golden_max(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> (f64, f64) {
    const INV_PHI: f64 = 0.618_033_988_749_894_8;
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let (mut fc, mut fd) = (f(c), f(d));
    let mut iter = 0;
    while (b - a) > tol && iter < 200 {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = f(d);
        }
        iter += 1;
    }
    // Compare the interior best with the bracket ends (a maximum at an end).
    let mut best = if fc > fd { (c, fc) } else { (d, fd) };
    for t in [a, b] {
        let v = f(t);
        if v > best.1 {
            best = (t, v);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_a_parabola_vertex() {
        // Source: analytic, max of 3 − (t − 0.3)² is 3 at 0.3.
        let (t, v) = golden_max(|t| 3.0 - (t - 0.3).powi(2), 0.0, 1.0, 1e-10);
        // The argmax of a smooth maximum is only defined to about sqrt(eps).
        assert!((t - 0.3).abs() < 1e-6, "{t}");
        assert!((v - 3.0).abs() < 1e-15);
    }

    #[test]
    fn passive_phase_needs_a_dip_and_a_second_rise() {
        let impact = [0.0, 5.0, 10.0, 8.0, 7.0, 9.0, 20.0, 10.0];
        assert_eq!(passive_phase(&impact), Some((2, 4)));
        let monotone = [0.0, 1.0, 2.0, 3.0, 4.0];
        assert_eq!(passive_phase(&monotone), None);
        let falling_only = [0.0, 5.0, 10.0, 8.0, 7.0];
        assert_eq!(passive_phase(&falling_only), None);
    }
}
