//! Small signal tools shared by the model and the analysis of measured forces.

/// The passive (impact) peak of a vertical force sampled uniformly from
/// touch-down: the first maximum after which the force drops by at least 2%
/// of that maximum before rising again. Returns (index of the peak, index of
/// the trough after it), or `None` when the force rises to its active peak
/// without such a dip.
pub fn passive_phase(fy: &[f64]) -> Option<(usize, usize)> {
    passive_phase_with(fy.len(), |i| fy[i])
}

/// [`passive_phase`] of the `len` samples `fy(0)`, `fy(1)`, …, asking for
/// each sample once and only as far as the decision needs (the model's
/// summary computes its samples on demand: the two-mass force is decided
/// within its first 20–30 ms of an 80 ms window).
pub fn passive_phase_with(len: usize, fy: impl FnMut(usize) -> f64) -> Option<(usize, usize)> {
    passive_phase_thresholds(len, fy, 0.0, 0.0)
}

/// [`passive_phase_with`] for measured forces: a maximum counts as the
/// passive peak only if it reaches `min_peak` (N), and the dip after it must
/// be deeper than `min_dip` (N) as well as 2% of the peak, so that noise on
/// the first rise is not taken for an impact.
pub fn passive_phase_thresholds(
    len: usize,
    fy: impl FnMut(usize) -> f64,
    min_peak: f64,
    min_dip: f64,
) -> Option<(usize, usize)> {
    let mut s = OnDemand {
        f: fy,
        values: Vec::with_capacity(len),
    };
    let mut peak = 0usize;
    let mut i = 1;
    while i < len {
        let (fi, fp) = (s.get(i), s.get(peak));
        if fi > fp {
            peak = i;
        } else if fp > 0.0 && fp >= min_peak && fi < (0.98 * fp).min(fp - min_dip) {
            // A dip: walk to the trough.
            let mut trough = i;
            while trough + 1 < len && s.get(trough + 1) <= s.get(trough) {
                trough += 1;
            }
            if trough + 1 >= len {
                // The force only fell until the end of the window: no second rise.
                return None;
            }
            return Some((peak, trough));
        }
        i += 1;
    }
    None
}

/// Samples computed in order on first use and kept.
struct OnDemand<F> {
    f: F,
    values: Vec<f64>,
}

impl<F: FnMut(usize) -> f64> OnDemand<F> {
    fn get(&mut self, i: usize) -> f64 {
        while self.values.len() <= i {
            let v = (self.f)(self.values.len());
            self.values.push(v);
        }
        self.values[i]
    }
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

/// Brent's method for the maximum of a unimodal `f` on [a, b]: golden-section
/// steps safeguarding parabolic interpolation (R. P. Brent, *Algorithms for
/// Minimization without Derivatives*, 1973, ch. 5, procedure `localmin`),
/// converging to about `tol` + 1.5e-8 |t| in the argument, typically in a
/// third of [`golden_max`]'s evaluations. Returns (argmax, max); like
/// [`golden_max`] it also compares the bracket ends.
pub fn brent_max(f: impl Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> (f64, f64) {
    // (3 − √5)/2, the golden-section fraction.
    const C: f64 = 0.381_966_011_250_105_1;
    // √(machine ε): the relative resolution of a smooth extremum.
    const EPS: f64 = 1.490_116_119_384_765_6e-8;
    // Minimise −f.
    let g = |t: f64| -f(t);
    let (mut a, mut b) = (a.min(b), a.max(b));
    let mut x = a + C * (b - a);
    let (mut w, mut v) = (x, x);
    let mut fx = g(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        let tol1 = EPS * x.abs() + tol / 3.0;
        let tol2 = 2.0 * tol1;
        if (x - m).abs() <= tol2 - 0.5 * (b - a) {
            break;
        }
        let mut golden = true;
        if e.abs() > tol1 {
            // Fit a parabola through x, w, v.
            let r = (x - w) * (fx - fv);
            let q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            let mut q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            // Accept the parabolic step if it falls inside the bracket and
            // moves less than half the step before last.
            if p.abs() < (0.5 * q * e).abs() && p > q * (a - x) && p < q * (b - x) {
                e = d;
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(m - x);
                }
                golden = false;
            }
        }
        if golden {
            e = if x < m { b - x } else { a - x };
            d = C * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = g(u);
        if fu <= fx {
            if u < x {
                b = x;
            } else {
                a = x;
            }
            (v, fv, w, fw, x, fx) = (w, fw, x, fx, u, fu);
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                (v, fv, w, fw) = (w, fw, u, fu);
            } else if fu <= fv || v == x || v == w {
                (v, fv) = (u, fu);
            }
        }
    }
    let mut best = (x, -fx);
    for t in [a, b] {
        let val = f(t);
        if val > best.1 {
            best = (t, val);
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

    #[test]
    fn a_measured_impact_must_dip_by_both_its_share_and_its_newtons() {
        // Source: the rule of `passive_phase_thresholds` by hand, with a peak
        // of 1000 N and `min_dip` 50 N: the dip must fall below
        // min(0.98 · 1000, 1000 − 50) = 950 N. A fall to 960 N (4%, but
        // only 40 N) is noise on the rise; one to 940 N is an impact. A
        // peak below `min_peak` is not one at all.
        let at = |f: &'static [f64], min_peak, min_dip| {
            passive_phase_thresholds(f.len(), |i| f[i], min_peak, min_dip)
        };
        const SHALLOW: [f64; 7] = [0.0, 500.0, 1000.0, 960.0, 955.0, 1500.0, 2000.0];
        const DEEP: [f64; 7] = [0.0, 500.0, 1000.0, 960.0, 940.0, 1500.0, 2000.0];
        assert_eq!(at(&SHALLOW, 0.0, 50.0), None);
        assert_eq!(at(&SHALLOW, 0.0, 0.0), Some((2, 4)));
        assert_eq!(at(&DEEP, 0.0, 50.0), Some((2, 4)));
        assert_eq!(at(&DEEP, 1000.0, 50.0), Some((2, 4)));
        assert_eq!(at(&DEEP, 1000.5, 50.0), None);
        // Exactly 50 N below (integer newtons reach it) is not deeper.
        const TIED: [f64; 7] = [0.0, 500.0, 1000.0, 960.0, 950.0, 1500.0, 2000.0];
        assert_eq!(at(&TIED, 0.0, 50.0), None);
        // A flat top (a plate's quantised force) peaks at its first sample.
        const FLAT: [f64; 7] = [0.0, 1000.0, 1000.0, 900.0, 880.0, 1500.0, 2000.0];
        assert_eq!(at(&FLAT, 0.0, 50.0), Some((1, 4)));
    }

    #[test]
    fn golden_section_takes_the_steps_its_ratio_needs() {
        // Source: each golden step shrinks the bracket by 1/φ = 0.618…, so
        // [0, 1] to a width of 1e-10 takes ⌈ln 1e-10 / ln 0.618⌉ = 48 steps:
        // 2 first evaluations, 48 steps of one each and the two ends, 52; a
        // bracket [2, 3] of the same width takes the same.
        use std::cell::Cell;
        let steps = (1e-10f64.ln() / INV_PHI_TEST.ln()).ceil() as usize;
        assert_eq!(steps, 48);
        for (a, b, at) in [(0.0, 1.0, 0.3), (2.0, 3.0, 2.7)] {
            let n = Cell::new(0);
            let (t, _) = golden_max(
                |t| {
                    n.set(n.get() + 1);
                    -(t - at) * (t - at)
                },
                a,
                b,
                1e-10,
            );
            assert!((t - at).abs() < 1e-6, "{t} vs {at}");
            assert_eq!(n.get(), 2 + steps + 2, "on [{a}, {b}]");
        }
    }
    const INV_PHI_TEST: f64 = 0.618_033_988_749_894_8;

    #[test]
    fn both_maximisers_return_the_best_point_they_evaluated() {
        // Source: the methods' contract: the result is the largest value
        // seen, interior or end, with its argument (checked with coarse
        // tolerances, where the last two interior points differ).
        use std::cell::RefCell;
        type Max = fn(&dyn Fn(f64) -> f64, f64, f64, f64) -> (f64, f64);
        let golden: Max = |f, a, b, tol| golden_max(f, a, b, tol);
        let brent: Max = |f, a, b, tol| brent_max(f, a, b, tol);
        let fs: [fn(f64) -> f64; 3] = [
            |t| -(t - 0.3) * (t - 0.3),
            |t| (3.0 * t).sin() * (-t).exp(),
            |t| -(t - 0.91).abs(),
        ];
        for (name, max) in [("golden", golden), ("brent", brent)] {
            for f in fs {
                for tol in [0.2, 0.05, 1e-3] {
                    let seen = RefCell::new(Vec::new());
                    let g = |t: f64| {
                        let v = f(t);
                        seen.borrow_mut().push((t, v));
                        v
                    };
                    let (t, v) = max(&g, 0.0, 1.0, tol);
                    let best = seen
                        .borrow()
                        .iter()
                        .copied()
                        .max_by(|a, b| a.1.total_cmp(&b.1))
                        .unwrap();
                    assert_eq!(v, best.1, "{name}, tol {tol}: {v} at {t}, best {best:?}");
                    assert_eq!(v, f(t), "{name}, tol {tol}");
                }
            }
        }
    }

    #[test]
    fn brent_agrees_with_golden_section_in_fewer_evaluations() {
        // Source: analytic maxima; golden_max as the reference method.
        use std::cell::Cell;
        // (f, a, b, argmax)
        type Case = (fn(f64) -> f64, f64, f64, f64);
        let cases: [Case; 4] = [
            // 3 − (t − 0.3)², max 3 at 0.3
            (|t| 3.0 - (t - 0.3).powi(2), 0.0, 1.0, 0.3),
            // t e^(−t), max 1/e at 1
            (|t| t * (-t).exp(), 0.0, 4.0, 1.0),
            // sin on [0, 3], max 1 at π/2
            (f64::sin, 0.0, 3.0, std::f64::consts::FRAC_PI_2),
            // monotone: the maximum is at the right end
            (|t| t, 0.0, 1.0, 1.0),
        ];
        for (f, a, b, at) in cases {
            let (n_brent, n_golden) = (Cell::new(0), Cell::new(0));
            let (tb, vb) = brent_max(
                |t| {
                    n_brent.set(n_brent.get() + 1);
                    f(t)
                },
                a,
                b,
                1e-10,
            );
            let (tg, vg) = golden_max(
                |t| {
                    n_golden.set(n_golden.get() + 1);
                    f(t)
                },
                a,
                b,
                1e-10,
            );
            assert!((tb - at).abs() < 1e-6, "argmax {tb} vs {at}");
            assert!(
                (vb - vg).abs() <= 1e-14 * vg.abs().max(1.0),
                "max {vb} vs {vg}"
            );
            assert!((tb - tg).abs() < 1e-6, "{tb} vs {tg}");
            assert!(
                n_brent.get() < n_golden.get(),
                "{} vs {}",
                n_brent.get(),
                n_golden.get()
            );
        }
    }

    #[test]
    fn passive_phase_on_demand_reads_only_what_it_needs() {
        let impact = [0.0, 5.0, 10.0, 8.0, 7.0, 9.0, 20.0, 10.0, 30.0, 40.0];
        let read = std::cell::Cell::new(0);
        let got = passive_phase_with(impact.len(), |i| {
            read.set(read.get().max(i + 1));
            impact[i]
        });
        assert_eq!(got, Some((2, 4)));
        assert_eq!(read.get(), 6, "samples read");
    }

    #[test]
    fn brent_takes_parabolic_steps_where_they_are_exact() {
        // Source: Brent (1973), ch. 5. On a parabola the interpolating
        // parabola is the function itself, so after the golden start the
        // parabolic steps land on the vertex; on smooth maxima the method
        // converges superlinearly. The bounds are this implementation's
        // evaluation counts (2026-12-24); a safeguard that rejected good
        // parabolic steps, or kept the wrong points for the next parabola,
        // falls back to golden-section steps and needs more.
        use std::cell::Cell;
        type Case = (fn(f64) -> f64, f64, f64, f64, usize);
        let cases: [Case; 4] = [
            (|t| 3.0 - (t - 0.3).powi(2), 0.0, 1.0, 0.3, BRENT_PARABOLA),
            (
                |t| 3.0 - (t - 0.8).powi(2),
                0.0,
                1.0,
                0.8,
                BRENT_PARABOLA_RIGHT,
            ),
            (|t| t * (-t).exp(), 0.0, 4.0, 1.0, BRENT_TEXP),
            (f64::sin, 0.0, 3.0, std::f64::consts::FRAC_PI_2, BRENT_SIN),
        ];
        for (f, a, b, at, most) in cases {
            let n = Cell::new(0);
            let (t, _) = brent_max(
                |t| {
                    n.set(n.get() + 1);
                    f(t)
                },
                a,
                b,
                1e-10,
            );
            assert!((t - at).abs() < 1e-7, "argmax {t} vs {at}");
            assert!(
                n.get() <= most,
                "{} evaluations for the maximum at {at}, at most {most}",
                n.get()
            );
        }
    }
    // (golden_max needs about 52–55 on these cases: 48–51 golden steps.)
    const BRENT_PARABOLA: usize = 25;
    const BRENT_PARABOLA_RIGHT: usize = 8;
    const BRENT_TEXP: usize = 14;
    const BRENT_SIN: usize = 11;
}
