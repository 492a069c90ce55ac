//! The design's report, in Markdown: angles in urad, speeds in urad/s, probabilities in percent.

use super::*;
use std::fmt::Write as _;

fn rd_text(r: Option<f64>) -> String {
    r.map_or_else(|| "-".into(), |r| format!("{:.3}", r / URAD))
}

/// An estimate with its interval, in percent.
fn interval(e: &Evaluation) -> String {
    format!("{} [{}, {}]", pct(e.p_fail), pct(e.low), pct(e.high))
}

/// The no-jitter P_fail of a design, and whether it leans on the jitter.
fn leaning(s: &SpeedDesign, f: &Found) -> String {
    let alone = f.no_jitter().map_or_else(|| "-".into(), interval);
    if f.gap_filling {
        format!("{alone} | **gap-filling** ({:.2} x 2 R_d)", f.exact.track_width / (2.0 * s.rd))
    } else {
        format!("{alone} | no")
    }
}

impl UncertaintySet {
    /// The set as the report states it.
    pub fn describe(&self) -> String {
        format!(
            "sigma_n x{} to x{}, correlation times x{} to x{}, {}; a width is allowed where the upper bound stays within the \
             target at each of: {}",
            self.sigma_n[0],
            self.sigma_n[1],
            self.tau[0],
            self.tau[1],
            if self.no_jitter { "and the no-jitter limit" } else { "without the no-jitter limit" },
            self.points().iter().map(JitterScale::to_string).collect::<Vec<_>>().join("; ")
        )
    }
}

impl Design {
    /// The report: for the architect, the design to fly per controller and what would change
    /// it; per controller, the nominal designs beside the paper's, the robust ones across the
    /// set, the best, the model uncertainty and every speed's sensitivity. Angles in urad, speeds
    /// in urad/s, probabilities in percent.
    pub fn markdown(&self) -> String {
        let mut m = String::new();
        let level = 100.0 * self.level;
        let _ = writeln!(
            m,
            "Target P_fail {} %: the upper bound of the exact model's {level} % Clopper-Pearson interval at or below it. \
             sigma_uc {} urad, F {}; seed {}; sampling {:?}; {} exact runs computed by this run (the others read \
             back from campaigns already done).\n",
            pct(self.target),
            self.sigma_uc / URAD,
            self.confidence,
            self.seed,
            self.sampling,
            self.computed
        );
        match &self.robust {
            Some(set) => {
                let _ = writeln!(m, "Uncertainty set of the robust designs (`--robust`): {}.\n", set.describe());
            }
            None => {
                let _ = writeln!(m, "Nominal designs only (`--nominal`): the modelled jitter is trusted.\n");
            }
        }
        self.architect(&mut m);
        for c in &self.controllers {
            self.controller(&mut m, c);
        }
        m
    }

    /// The section for an architect: which design to fly per controller, why, and what would
    /// change the answer.
    fn architect(&self, m: &mut String) {
        let _ = writeln!(m, "## For the architect: the design to fly\n");
        for c in &self.controllers {
            let (b, n) = (&c.speeds[c.best], &c.speeds[c.best_nominal]);
            let (f, nf) = (b.flown(), &n.nominal);
            let _ = writeln!(
                m,
                "- **{}**: fly gamma {} urad/s, D_t {:.3} urad ({}), P_fail {} % at the modelled jitter, {} % at the worst \
                 jitter of the set ({}), T_ms {:.2} s.",
                c.controller.name(),
                b.speed / URAD,
                f.exact.track_width / URAD,
                if self.robust.is_some() { "robust" } else { "nominal" },
                interval(&f.exact),
                interval(f.worst()),
                f.worst().jitter,
                f.exact.t_ms
            );
            if self.robust.is_some() {
                let alone = nf.no_jitter().map_or_else(|| "-".into(), interval);
                let _ = writeln!(
                    m,
                    "  The nominal optimum is gamma {} urad/s, D_t {:.3} urad, P_fail {} %, T_ms {:.2} s{}; without jitter it \
                     fails {alone} %, and at the worst jitter of the set {} % ({}). {}",
                    n.speed / URAD,
                    nf.exact.track_width / URAD,
                    interval(&nf.exact),
                    nf.exact.t_ms,
                    if nf.gap_filling { ", a gap-filling design (D_t > 2 R_d)" } else { "" },
                    interval(&robust_worst(n)),
                    robust_worst(n).jitter,
                    if robust_worst(n).high > self.target {
                        "It is not one to fly: it meets the target only while the jitter is as modelled."
                    } else {
                        "It meets the target across the set as well."
                    }
                );
            }
            let mut why = Vec::new();
            if let Some(t) = &b.tornado {
                let mut rows: Vec<&Sensitivity> = t.changes.iter().collect();
                rows.sort_by(|x, y| {
                    (y.at_design.p_fail - t.reference.p_fail)
                        .abs()
                        .total_cmp(&(x.at_design.p_fail - t.reference.p_fail).abs())
                });
                for r in rows.iter().take(3) {
                    why.push(format!(
                        "{}{} moves its P_fail by {:+.2} pp",
                        r.parameter,
                        r.factor.map_or_else(String::new, |f| format!(" x{f}")),
                        100.0 * (r.at_design.p_fail - t.reference.p_fail)
                    ));
                }
            }
            if let Some(u) = &c.model_uncertainty {
                why.push(format!(
                    "the three models of a scan disagree by {} pp there (the model uncertainty)",
                    pct(u.spread)
                ));
            }
            // The search steps a width down until no bound of its set exceeds the target.
            why.push(format!(
                "its worst upper bound lies {:.2} pp below the target, so a change that adds more than that refuses it",
                100.0 * (self.target - f.worst().high)
            ));
            let _ = writeln!(m, "  What would change the answer: {}.", why.join("; "));
        }
        m.push('\n');
    }

    fn controller(&self, m: &mut String, c: &ControllerDesign) {
        let level = 100.0 * self.level;
        let _ = writeln!(m, "## Controller {}\n", c.controller.name());
        let _ = writeln!(m, "Nominal designs (the modelled jitter trusted), beside the paper's analytic design:\n");
        let _ = writeln!(
            m,
            "| gamma | R_d | analytic D_t | P_tot | exact P_fail there [{level} %] | within target | T_ms analytic | T_ms with exact P_fail | exact D_t | exact P_fail [{level} %] | exact T_ms | no-jitter P_fail at exact D_t | leans on jitter | effective R_d [interval] |"
        );
        let _ = writeln!(m, "|{}", " --- |".repeat(14));
        for s in &c.speeds {
            let (a, e) = (&s.analytic, &s.nominal.exact);
            let _ = writeln!(
                m,
                "| {} | {:.3} | {:.3} | {} | {} | {} | {:.2} | {:.2} | {:.3} | {} | {:.2} | {} | {} [{}, {}] |",
                s.speed / URAD,
                s.rd / URAD,
                a.track_width / URAD,
                pct(a.p_fail),
                interval(&a.exact),
                if a.exact.high <= self.target { "yes" } else { "no: overshoots" },
                a.t_ms,
                a.exact.t_ms,
                e.track_width / URAD,
                interval(e),
                e.t_ms,
                leaning(s, &s.nominal),
                rd_text(s.effective_rd.value),
                rd_text(s.effective_rd.low),
                rd_text(s.effective_rd.high),
            );
        }
        if c.speeds.iter().any(|s| s.robust.is_some()) {
            let _ = writeln!(
                m,
                "\nRobust designs (allowed at every jitter of the set; T_ms at the modelled jitter), beside the nominal:\n"
            );
            let _ = writeln!(
                m,
                "| gamma | 2 R_d | robust D_t | P_fail nominal jitter [{level} %] | worst jitter of the set | P_fail there [{level} %] | no-jitter P_fail | leans on jitter | robust T_ms | nominal D_t | nominal T_ms | T_ms the robustness costs |"
            );
            let _ = writeln!(m, "|{}", " --- |".repeat(12));
            for s in &c.speeds {
                let Some(r) = &s.robust else { continue };
                let _ = writeln!(
                    m,
                    "| {} | {:.3} | {:.3} | {} | {} | {} | {} | {:.2} | {:.3} | {:.2} | {:+.2} |",
                    s.speed / URAD,
                    2.0 * s.rd / URAD,
                    r.exact.track_width / URAD,
                    interval(&r.exact),
                    r.worst().jitter,
                    interval(r.worst()),
                    leaning(s, r),
                    r.exact.t_ms,
                    s.nominal.exact.track_width / URAD,
                    s.nominal.exact.t_ms,
                    r.exact.t_ms - s.nominal.exact.t_ms
                );
            }
        }
        let b = &c.speeds[c.best];
        let f = b.flown();
        let over = if b.analytic.exact.high > self.target {
            format!(
                "; the analytic design there overshoots: its exact P_fail is {} %, above the allowed {} %",
                interval(&b.analytic.exact),
                pct(self.target)
            )
        } else {
            String::new()
        };
        let stepped = if f.backed_off > 0 {
            format!(
                " (stepped down {:.2} % from the width its search chose, where its final evaluation put an upper bound above \
                 the target)",
                100.0 * self.sampling.resolution() * f64::from(f.backed_off)
            )
        } else {
            String::new()
        };
        let _ = writeln!(
            m,
            "\nThe design to fly: gamma {} urad/s, D_t {:.3} urad{stepped}, exact P_fail {} %, T_ms {:.2} s; \
             the analytic design at that speed (D_t {:.3} urad) takes {:.2} s with its exact P_fail (the design to fly: {:+.2} s against \
             it){over}.\n",
            b.speed / URAD,
            f.exact.track_width / URAD,
            interval(&f.exact),
            f.exact.t_ms,
            b.analytic.track_width / URAD,
            b.analytic.exact.t_ms,
            -b.saving()
        );
        let _ = writeln!(m, "At every jitter of its set and without jitter:\n");
        let _ = writeln!(m, "| jitter | in the set | P_fail [{level} %] | runs |");
        let _ = writeln!(m, "| --- | --- | --- | --- |");
        for e in std::iter::once(&f.exact).chain(&f.across) {
            let _ = writeln!(
                m,
                "| {} | {} | {} | {} |",
                e.jitter,
                if f.set.contains(&e.jitter) { "yes" } else { "no" },
                interval(e),
                e.runs
            );
        }
        m.push('\n');
        if let Some(u) = &c.model_uncertainty {
            let _ = writeln!(
                m,
                "Model uncertainty at that design (the modelled jitter): P_fail by each model of a scan, the spread among them \
                 {} pp.\n",
                pct(u.spread)
            );
            let _ = writeln!(m, "| model | P_fail [{level} %] | runs |");
            let _ = writeln!(m, "| --- | --- | --- |");
            for (model, e) in &u.models {
                let _ = writeln!(m, "| {model} | {} | {} |", interval(e), e.runs);
            }
            m.push('\n');
        }
        if c.speeds.iter().all(|s| s.tornado.is_some()) {
            let _ = writeln!(
                m,
                "Sensitivity of every speed's flown design: the change of its exact P_fail in pp at its width, one parameter \
                 changed, on the same {} runs (common random numbers: the differences are finer than the intervals). The \
                 last row puts the paper's hard-sphere camera in place of the energy the camera integrates.\n",
                self.sampling.compare
            );
            let header: Vec<String> = c
                .speeds
                .iter()
                .map(|s| {
                    format!(
                        "{} urad/s (D_t {:.3}, {} %)",
                        s.speed / URAD,
                        s.flown().exact.track_width / URAD,
                        pct(s.tornado.as_ref().expect("all").reference.p_fail)
                    )
                })
                .collect();
            let _ = writeln!(m, "| parameter | change | {} |", header.join(" | "));
            let _ = writeln!(m, "|{}", " --- |".repeat(2 + c.speeds.len()));
            let rows = c.speeds[0].tornado.as_ref().expect("all").changes.len();
            for k in 0..rows {
                let first = &c.speeds[0].tornado.as_ref().expect("all").changes[k];
                let cells: Vec<String> = c
                    .speeds
                    .iter()
                    .map(|s| {
                        let t = s.tornado.as_ref().expect("all");
                        format!("{:+.2}", 100.0 * (t.changes[k].at_design.p_fail - t.reference.p_fail))
                    })
                    .collect();
                let _ = writeln!(
                    m,
                    "| {} | {} | {} |",
                    first.parameter,
                    first.factor.map_or_else(|| "model".into(), |f| format!("x{f}")),
                    cells.join(" | ")
                );
            }
            m.push('\n');
        }
    }
}

/// A nominal design at the worst jitter of the robust set (its own worst where it has no robust
/// design beside it): how it fares where the robust design must hold.
fn robust_worst(s: &SpeedDesign) -> Evaluation {
    let set: Vec<JitterScale> = s.robust.as_ref().map_or_else(|| s.nominal.set.clone(), |r| r.set.clone());
    *std::iter::once(&s.nominal.exact)
        .chain(&s.nominal.across)
        .filter(|e| set.contains(&e.jitter))
        .max_by(|a, b| a.high.total_cmp(&b.high))
        .expect("the nominal")
}
