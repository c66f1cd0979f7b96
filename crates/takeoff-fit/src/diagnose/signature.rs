//! What each effect must leave in the record before a diagnosis may name it
//! the cause: its physical signature, and where a refit's gain lies (phase ×
//! component, measured from the refit's own residual).
//!
//! The table is keyed by effect name here rather than a method of the
//! model crate's `Effect`: the model knows nothing of fitting, residuals or
//! gains, and what counts as evidence is the diagnosis's rule (defended in
//! docs/diagnosis.md). An effect without an entry (a user's effect, the
//! `touchdown-state` candidate) has no signature beyond its gain.

use takeoff_model::Vec2;

/// Largest relative difference between the refitted model's passive peak
/// and the measured one for the swing mass's signature.
pub(super) const PEAK_FORCE_TOL: f64 = 0.20;

/// Largest difference between their times (s).
pub(super) const PEAK_TIME_TOL_S: f64 = 0.005;

/// Share of the gain an effect's signature region must hold.
const SHARE_COP_FX: f64 = 0.25;
const SHARE_STIFFENING_FY: f64 = 0.5;
const SHARE_LENGTHENING_LATE: f64 = 0.25;
const SHARE_DAMPING_EACH_HALF: f64 = 0.15;

/// The squared error a refit removes, by phase and component (N²); the
/// compression and extension halves (before and after the measured active
/// peak) too.
#[derive(Debug, Clone, Default)]
pub(super) struct Gains {
    /// (phase, component, SSR before − after).
    pub cells: Vec<(&'static str, &'static str, f64)>,
    /// Before the measured active peak (compression).
    pub compression: f64,
    /// After it (extension).
    pub extension: f64,
}

impl Gains {
    /// From the forces before (`f0`) and after (`f1`) a refit against the
    /// measured `fx`, `fy` at times `t`, with the phase `bounds` and the
    /// measured active peak's time `t_active`.
    pub(super) fn of(
        t: &[f64],
        fx: &[f64],
        fy: &[f64],
        f0: &[Vec2],
        f1: &[Vec2],
        bounds: &[(&'static str, f64, f64); 3],
        t_active: f64,
    ) -> Gains {
        let mut g = Gains::default();
        for &(name, a, b) in bounds {
            let (mut gx, mut gy) = (0.0, 0.0);
            for i in (0..t.len()).filter(|&i| t[i] >= a && t[i] < b) {
                gx += (f0[i].x - fx[i]).powi(2) - (f1[i].x - fx[i]).powi(2);
                gy += (f0[i].y - fy[i]).powi(2) - (f1[i].y - fy[i]).powi(2);
            }
            g.cells.push((name, "fx", gx));
            g.cells.push((name, "fy", gy));
        }
        for i in 0..t.len() {
            let d = (f0[i].x - fx[i]).powi(2) - (f1[i].x - fx[i]).powi(2)
                + (f0[i].y - fy[i]).powi(2)
                - (f1[i].y - fy[i]).powi(2);
            if t[i] < t_active {
                g.compression += d;
            } else {
                g.extension += d;
            }
        }
        g
    }

    /// Total squared error removed (N²).
    pub(super) fn total(&self) -> f64 {
        self.cells.iter().map(|c| c.2).sum()
    }

    /// The squared error removed in the cells that gain (N²): the shares
    /// are of this, so that a phase that loses does not inflate the others.
    fn positive(&self) -> f64 {
        self.cells.iter().map(|c| c.2.max(0.0)).sum()
    }

    /// Share of the gain in the cells that `keep` selects.
    fn share(&self, keep: impl Fn(&str, &str) -> bool) -> f64 {
        let tot = self.positive();
        if tot <= 0.0 {
            return 0.0;
        }
        self.cells
            .iter()
            .filter(|c| keep(c.0, c.1))
            .map(|c| c.2.max(0.0))
            .sum::<f64>()
            / tot
    }

    /// Where the gain lies, in words: the cells holding at least 10% of it,
    /// largest first ("its gain lies 62% in Fy passive, 30% in Fx active").
    pub(super) fn words(&self) -> String {
        let tot = self.positive();
        if self.total() <= 0.0 {
            return "the refit removes no squared error".into();
        }
        let mut cells: Vec<_> = self.cells.iter().filter(|c| c.2 / tot >= 0.1).collect();
        cells.sort_by(|a, b| b.2.total_cmp(&a.2));
        let parts: Vec<String> = cells
            .iter()
            .map(|c| {
                format!(
                    "{:.0}% in {} {}",
                    100.0 * c.2 / tot,
                    if c.1 == "fx" { "Fx" } else { "Fy" },
                    c.0
                )
            })
            .collect();
        format!("its gain lies {}", parts.join(", "))
    }
}

/// What the signature check sees.
pub(super) struct Evidence<'a> {
    /// The measured passive peak (N, s), if the record has one.
    pub measured_passive: Option<[f64; 2]>,
    /// The refitted model's passive peak (N, s), if it has one.
    pub refit_passive: Option<[f64; 2]>,
    /// Where the refit's gain lies.
    pub gains: &'a Gains,
    /// Body weight (N).
    pub bw: f64,
    /// RMSE change of the refit (N).
    pub delta_rmse_n: f64,
}

/// Whether `effect` has a physical signature in this table.
pub(super) fn has_signature(effect: &str) -> bool {
    matches!(
        effect,
        "swing-mass" | "cop-shift" | "leg-damping" | "stiffening-spring" | "leg-lengthening"
    )
}

/// Whether `effect`'s physical signature is in the record, and why, in words.
pub(super) fn check(effect: &str, ev: &Evidence) -> (bool, String) {
    let g = ev.gains;
    let pct = |s: f64| format!("{:.0}%", 100.0 * s);
    if g.total() <= 0.0 {
        return (false, "the refit removes no squared error".into());
    }
    match effect {
        "swing-mass" => match (ev.measured_passive, ev.refit_passive) {
            (None, _) => (
                false,
                format!(
                    "improves the shape (RMSE {:+.1} N; {}), but the record has no impact peak: not identified as a passive impact",
                    ev.delta_rmse_n,
                    g.words()
                ),
            ),
            (Some(m), Some(p))
                if (p[0] / m[0] - 1.0).abs() <= PEAK_FORCE_TOL
                    && (p[1] - m[1]).abs() <= PEAK_TIME_TOL_S =>
            {
                (
                    true,
                    format!(
                        "the record's impact peak ({:.2} BW at {:.1} ms) is reproduced by the refit ({:.2} BW at {:.1} ms)",
                        m[0] / ev.bw,
                        m[1] * 1e3,
                        p[0] / ev.bw,
                        p[1] * 1e3
                    ),
                )
            }
            (Some(m), p) => (
                false,
                format!(
                    "the record has an impact peak ({:.2} BW at {:.1} ms) but the refit does not reproduce it ({}; within {:.0}% and {:.0} ms needed): not identified as a passive impact",
                    m[0] / ev.bw,
                    m[1] * 1e3,
                    p.map_or("no passive peak".to_string(), |p| format!(
                        "{:.2} BW at {:.1} ms",
                        p[0] / ev.bw,
                        p[1] * 1e3
                    )),
                    100.0 * PEAK_FORCE_TOL,
                    PEAK_TIME_TOL_S * 1e3
                ),
            ),
        },
        "cop-shift" => {
            let s = g.share(|_, c| c == "fx");
            (
                s >= SHARE_COP_FX,
                format!(
                    "{} of its gain is in Fx, the force direction (at least {} needed)",
                    pct(s),
                    pct(SHARE_COP_FX)
                ),
            )
        }
        "stiffening-spring" => {
            // A stiffer spring changes the leg force's magnitude, not its
            // direction: the gain lies in Fy (the refitted spring-mass
            // parameters spread it over the phases around the active peak).
            let s = g.share(|_, c| c == "fy");
            (
                s >= SHARE_STIFFENING_FY,
                format!(
                    "{} of its gain is in Fy, the leg force's magnitude (at least {} needed)",
                    pct(s),
                    pct(SHARE_STIFFENING_FY)
                ),
            )
        }
        "leg-lengthening" => {
            let s = g.share(|p, _| p == "late");
            (
                s >= SHARE_LENGTHENING_LATE,
                format!(
                    "{} of its gain is in the late phase (at least {} needed)",
                    pct(s),
                    pct(SHARE_LENGTHENING_LATE)
                ),
            )
        }
        "leg-damping" => {
            let tot = g.positive().max(1e-300);
            let (c, e) = (g.compression / tot, g.extension / tot);
            (
                c >= SHARE_DAMPING_EACH_HALF && e >= SHARE_DAMPING_EACH_HALF,
                format!(
                    "its gain is {} in compression and {} in extension (a damper acts in both, with opposite signs; at least {} each needed)",
                    pct(c),
                    pct(e),
                    pct(SHARE_DAMPING_EACH_HALF)
                ),
            )
        }
        // Checked where the candidate is made (diagnose/touchdown.rs), from
        // the touch-down check and the contact time, not from the gain.
        super::touchdown::TOUCHDOWN_STATE => (
            true,
            "its signature is the record's own: a touch-down check that disagrees with the given state, or a contact time the fit misses".into(),
        ),
        _ => (true, "no signature beyond its gain".into()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gains from five samples against a measured (1, 2) N, by hand:
    ///
    /// | t (s) | phase | f0 | f1 | gain x | gain y |
    /// |---|---|---|---|---|---|
    /// | −0.010 | passive | (2, 2) | (1, 2) | 1 − 0 = 1 | 0 |
    /// | 0.005 | passive | (3, 5) | (2, 3) | 4 − 1 = 3 | 9 − 1 = 8 |
    /// | 0.020 | passive | (1, 3) | (1, 6) | 0 | 1 − 16 = −15 |
    /// | 0.050 | active | (1, 6) | (1, 2) | 0 | 16 |
    /// | 0.130 | late | (4, 2) | (2, 2) | 9 − 1 = 8 | 0 |
    fn five() -> Gains {
        let t = [-0.010, 0.005, 0.020, 0.050, 0.130];
        let f0 = [(2.0, 2.0), (3.0, 5.0), (1.0, 3.0), (1.0, 6.0), (4.0, 2.0)];
        let f1 = [(1.0, 2.0), (2.0, 3.0), (1.0, 6.0), (1.0, 2.0), (2.0, 2.0)];
        let v = |f: &[(f64, f64)]| f.iter().map(|&(x, y)| Vec2::new(x, y)).collect::<Vec<_>>();
        let bounds = super::super::phases::phase_bounds(0.150, 0.040, 0.030, 0.130);
        Gains::of(&t, &[1.0; 5], &[2.0; 5], &v(&f0), &v(&f1), &bounds, 0.030)
    }

    #[test]
    fn the_gains_by_phase_component_and_half_by_hand() {
        let g = five();
        assert_eq!(
            g.cells,
            vec![
                ("passive", "fx", 4.0),
                ("passive", "fy", -7.0),
                ("active", "fx", 0.0),
                ("active", "fy", 16.0),
                ("late", "fx", 8.0),
                ("late", "fy", 0.0),
            ]
        );
        // Before the active peak at 30 ms: 1 + 11 − 15; after: 16 + 8.
        assert_eq!(g.compression, -3.0);
        assert_eq!(g.extension, 24.0);
        assert_eq!(g.total(), 21.0);
        // Shares are of the cells that gain (28 N²): Fx holds 12 of it.
        assert!((g.share(|_, c| c == "fx") - 12.0 / 28.0).abs() < 1e-15);
        assert!((g.share(|p, _| p == "late") - 8.0 / 28.0).abs() < 1e-15);
        assert_eq!(
            g.words(),
            "its gain lies 57% in Fy active, 29% in Fx late, 14% in Fx passive"
        );
        assert_eq!(Gains::default().share(|_, _| true), 0.0);
    }

    fn evidence(
        gains: &Gains,
        measured: Option<[f64; 2]>,
        refit: Option<[f64; 2]>,
    ) -> Evidence<'_> {
        Evidence {
            measured_passive: measured,
            refit_passive: refit,
            gains,
            bw: 700.0,
            delta_rmse_n: -5.0,
        }
    }

    #[test]
    fn a_passive_impact_needs_the_record_s_peak_reproduced_within_20_percent_and_5_ms() {
        // Source: PEAK_FORCE_TOL 20%, PEAK_TIME_TOL_S 5 ms; a 1000 N impact
        // at 15 ms.
        let g = five();
        let m = Some([1000.0, 0.015]);
        let swing = |refit: Option<[f64; 2]>| check("swing-mass", &evidence(&g, m, refit)).0;
        assert!(swing(Some([1150.0, 0.0185])));
        assert!(swing(Some([810.0, 0.0115])));
        assert!(!swing(Some([1210.0, 0.015])), "21% too high");
        assert!(!swing(Some([790.0, 0.015])), "21% too low");
        assert!(!swing(Some([1000.0, 0.0205])), "5.5 ms late");
        assert!(!swing(Some([1000.0, 0.0095])), "5.5 ms early");
        assert!(!swing(None), "the refit has no impact");
        let (present, why) = check("swing-mass", &evidence(&g, None, Some([1000.0, 0.015])));
        assert!(!present);
        assert!(why.contains("the record has no impact peak"), "{why}");
    }

    /// Gains with `a` N² in `(phase, component)` and `b` N² in the other cell.
    fn two_cells(
        a: (&'static str, &'static str, f64),
        b: (&'static str, &'static str, f64),
    ) -> Gains {
        Gains {
            cells: vec![a, b],
            compression: 0.0,
            extension: 0.0,
        }
    }

    #[test]
    fn each_signature_share_decides_on_both_sides_of_its_limit() {
        // Source: by hand; the limits SHARE_COP_FX 25%, SHARE_STIFFENING_FY
        // 50%, SHARE_LENGTHENING_LATE 25%, out of 100 N² gained.
        let is = |effect: &str, g: &Gains| check(effect, &evidence(g, None, None)).0;
        let fx_fy = |x: f64| two_cells(("active", "fx", x), ("active", "fy", 100.0 - x));
        assert!(is("cop-shift", &fx_fy(26.0)));
        assert!(!is("cop-shift", &fx_fy(24.0)));
        assert!(is("stiffening-spring", &fx_fy(49.0)));
        assert!(!is("stiffening-spring", &fx_fy(51.0)));
        let late = |l: f64| two_cells(("late", "fy", l), ("active", "fy", 100.0 - l));
        assert!(is("leg-lengthening", &late(26.0)));
        assert!(!is("leg-lengthening", &late(24.0)));
        // A phase that loses does not count against the others: 26 N² late
        // and 74 N² active of 100 gained, with 50 N² lost in Fx passive.
        let mut g = late(26.0);
        g.cells.push(("passive", "fx", -50.0));
        assert!(is("leg-lengthening", &g));
        // A damper gains in both halves, at least 15% each.
        let halves = |c: f64, e: f64| Gains {
            compression: c,
            extension: e,
            ..fx_fy(50.0)
        };
        assert!(is("leg-damping", &halves(84.0, 16.0)));
        assert!(is("leg-damping", &halves(16.0, 84.0)));
        assert!(!is("leg-damping", &halves(90.0, 10.0)));
        assert!(!is("leg-damping", &halves(10.0, 90.0)));
        // No gain, no signature; an effect without one passes on its gain.
        let none = fx_fy(0.0);
        let lost = two_cells(("active", "fy", -1.0), ("late", "fy", 0.0));
        assert!(!is("cop-shift", &lost));
        assert!(!is("a-user-effect", &lost));
        assert!(is("a-user-effect", &none));
        assert!(has_signature("leg-damping") && !has_signature("a-user-effect"));
    }
}
