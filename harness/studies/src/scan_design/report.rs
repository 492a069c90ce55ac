//! The design's report, in Markdown: angles in urad, speeds in urad/s, probabilities in percent.

use super::*;
use std::fmt::Write as _;

fn rd_text(r: Option<f64>) -> String {
    r.map_or_else(|| "-".into(), |r| format!("{:.3}", r / URAD))
}

impl Design {
    /// The report: per controller, the designs beside the paper's, the best, the effective R_d
    /// and the sensitivity. Angles in urad, speeds in urad/s, probabilities in percent.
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
        for c in &self.controllers {
            let _ = writeln!(m, "## PaperController {}\n", c.controller.name());
            let _ = writeln!(
                m,
                "| gamma | R_d | analytic D_t | P_tot | exact P_fail there [{level} %] | within target | T_ms analytic | T_ms with exact P_fail | exact D_t | exact P_fail [{level} %] | exact T_ms | saved | effective R_d [interval] |"
            );
            let _ = writeln!(m, "|{}", " --- |".repeat(13));
            for s in &c.speeds {
                let (a, e) = (&s.analytic, &s.exact);
                let _ = writeln!(
                    m,
                    "| {} | {:.3} | {:.3} | {} | {} [{}, {}] | {} | {:.2} | {:.2} | {:.3} | {} [{}, {}] | {:.2} | {:.2} | {} [{}, {}] |",
                    s.speed / URAD,
                    s.rd / URAD,
                    a.track_width / URAD,
                    pct(a.p_fail),
                    pct(a.exact.p_fail),
                    pct(a.exact.low),
                    pct(a.exact.high),
                    if a.exact.high <= self.target { "yes" } else { "no: overshoots" },
                    a.t_ms,
                    a.exact.t_ms,
                    e.track_width / URAD,
                    pct(e.p_fail),
                    pct(e.low),
                    pct(e.high),
                    e.t_ms,
                    s.saving(),
                    rd_text(s.effective_rd.value),
                    rd_text(s.effective_rd.low),
                    rd_text(s.effective_rd.high),
                );
            }
            let b = &c.speeds[c.best];
            let over = if b.analytic.exact.high > self.target {
                format!(
                    "; the analytic design there overshoots: its exact P_fail is {} % [{}, {}], above the allowed {} %",
                    pct(b.analytic.exact.p_fail),
                    pct(b.analytic.exact.low),
                    pct(b.analytic.exact.high),
                    pct(self.target)
                )
            } else {
                String::new()
            };
            let _ = writeln!(
                m,
                "\nThe design to fly: gamma {} urad/s, D_t {:.3} urad, exact P_fail {} % [{}, {}], T_ms {:.2} s; \
                 the analytic design at that speed (D_t {:.3} urad) takes {:.2} s with its exact P_fail ({:.2} s saved){over}.\n",
                b.speed / URAD,
                b.exact.track_width / URAD,
                pct(b.exact.p_fail),
                pct(b.exact.low),
                pct(b.exact.high),
                b.exact.t_ms,
                b.analytic.track_width / URAD,
                b.analytic.exact.t_ms,
                b.saving()
            );
            if !c.sensitivity.is_empty() {
                let _ = writeln!(
                    m,
                    "Sensitivity of that design to +-10 % (exact P_fail at its width, and T_ms of the design found again):\n"
                );
                let _ = writeln!(
                    m,
                    "| parameter | factor | exact P_fail at D_t {:.3} | its change | redesigned D_t | its T_ms | change of T_ms |",
                    b.exact.track_width / URAD
                );
                let _ = writeln!(m, "| --- | --- | --- | --- | --- | --- | --- |");
                for s in &c.sensitivity {
                    let _ = writeln!(
                        m,
                        "| {} | {} | {} [{}, {}] | {:+.2} pp | {:.3} | {:.2} | {:+.2} s |",
                        s.parameter,
                        s.factor,
                        pct(s.at_design.p_fail),
                        pct(s.at_design.low),
                        pct(s.at_design.high),
                        100.0 * (s.at_design.p_fail - b.exact.p_fail),
                        s.redesigned.track_width / URAD,
                        s.redesigned.t_ms,
                        s.redesigned.t_ms - b.exact.t_ms
                    );
                }
                m.push('\n');
            }
        }
        m
    }
}
