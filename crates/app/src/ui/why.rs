//! "Why it converges": the proof of Theorem 1 read live at the current sample — `V4` (18) and
//! the terms of its rate (20) (which pull `V4` down now, which does not), the paper's two
//! conditions for `V̇4 ≤ 0`, `V̇5` (21), whether the saturation (12) caps `e1`, the thrust's
//! sign (17), the timing law's α condition (23)/(24), (28)/(29) and which regime it is in
//! now (`Controller::timing_state`: (28)'s bump active or not). Under Lee's controller,
//! `Ψ` and its rate instead. Every number comes from `rotorpath_core::explain`; one that is not
//! finite shows "—" with the reason on hover. (The labels write |x| for the norm and a·b for
//! the dot product: egui's default fonts have neither ‖ nor ᵀ.)

use egui::{Color32, RichText};
use rotorpath_core::control::{AnyController, ControlError, Gains, TimingState};
use rotorpath_core::explain::{LeeWhy, PaperWhy};
use rotorpath_core::{TimingConditions, TimingLaw};

use crate::flight::Flight;

/// What each equation number says, for its hover text.
pub const EQUATIONS: [(&str, &str); 11] = [
    (
        "(12)",
        "Saturation: σ(x) = pmax·x/(1 + |x|). It caps the position correction at pmax, so \
         a far-away vehicle is not asked for an unbounded acceleration",
    ),
    (
        "(14)",
        "Desired thrust Td = m|a| with a = k1²k2 e2 + k1 dσ(e1)/dt + g u3 − d²p_d/dt²",
    ),
    (
        "(17)",
        "Thrust law T = Td · r3d·r3: negative while the body axis r3 points away from the \
         desired r3d (the rotors then push toward the belly)",
    ),
    (
        "(18)",
        "Lyapunov function V4 = ½(|e1|² + |e2|² + |e3|² + |e4|²), with e4 the angular-velocity \
         error of (18)",
    ),
    (
        "(20)",
        "dV4/dt = −k1 e1·σ(e1) + k1 e1·e2 − k1k2|e2|² − k3|r3 × r3d|² − k4|e4|² along the \
         closed loop of (17) and (19); only k1 e1·e2 has no sign",
    ),
    (
        "(21)",
        "V5 = ½(|e2|² + |e3|² + |e4|²), dV5/dt = −k1k2|e2|² − k3|r3 × r3d|² − k4|e4|² ≤ 0 for \
         any positive gains: the proof's fallback where neither condition for dV4/dt ≤ 0 holds",
    ),
    (
        "(23)",
        "Path condition of timing law (28): the binormal never goes horizontal, |b_z| > α \
         along the whole path",
    ),
    (
        "(24)",
        "Path condition of timing law (29): the tangent never goes horizontal, |t_z| > α \
         (unit-speed path)",
    ),
    (
        "(28)",
        "Timing law for d²γ/dt² on paths with (23): tracks dγ_d/dt away from the bump, and \
         near it keeps a ≠ 0 so r3d stays defined; Lemma 2 needs ε < g·α",
    ),
    (
        "(29)",
        "Timing law for d²γ/dt² on unit-speed paths with (24): −kγ σ(dγ/dt − dγ_d/dt) + v1; \
         Lemma 3 needs kγ < g·α",
    ),
    (
        "Thm 1",
        "Theorem 1 (proof): dV4/dt ≤ 0 with an appropriate choice of gains as long as \
         |e1| < pmax − 1 or |e2| < |σ(e1)|; elsewhere V5 decreases (21) until one of them holds",
    ),
];

/// The hover text of an equation number (an unknown one says so, never panics).
#[must_use]
pub fn equation_text(number: &str) -> &'static str {
    EQUATIONS
        .iter()
        .find(|(n, _)| *n == number)
        .map_or("(no description)", |(_, t)| t)
}

/// An equation number, its meaning on hover.
fn eq(ui: &mut egui::Ui, number: &'static str) {
    ui.label(RichText::new(number).weak().underline())
        .on_hover_text(equation_text(number));
}

/// A number for the panel, or "—" with why it is missing on hover.
fn value(ui: &mut egui::Ui, x: f64, decimals: usize, unit: &str) {
    if x.is_finite() {
        ui.monospace(format!("{}{unit}", fixed_or_small(x, decimals)));
    } else {
        ui.monospace("—").on_hover_text(
            "not a finite number at this state (the errors overflow f64), so it is not shown",
        );
    }
}

/// `x` with `decimals` decimals, or in scientific notation when that would show no digit
/// (so a small negative term reads −3.5e-10, not −0.000).
fn fixed_or_small(x: f64, decimals: usize) -> String {
    // 10^-decimals without a float power (the decimals are a handful).
    let mut unit_in_last_place = 1.0;
    for _ in 0..decimals {
        unit_in_last_place /= 10.0;
    }
    if x != 0.0 && x.abs() < unit_in_last_place {
        format!("{x:.1e}")
    } else {
        format!("{x:.decimals$}")
    }
}

fn yes_no(ui: &mut egui::Ui, holds: bool) {
    let (text, color) = if holds {
        ("yes", Color32::from_rgb(110, 210, 90))
    } else {
        ("no", ui.visuals().warn_fg_color)
    };
    ui.label(RichText::new(text).color(color).strong());
}

/// The words for a term's sign (`≤ 0 always` for the four definite ones).
fn sign_word(x: f64, definite: bool) -> &'static str {
    match (definite, x > 0.0) {
        (true, _) => "≤ 0 always",
        (false, true) => "no sign: positive now",
        (false, false) => "no sign: not positive now",
    }
}

fn paper(
    ui: &mut egui::Ui,
    w: &PaperWhy,
    gains: &Gains,
    timing: Option<&TimingConditions>,
    now: Result<TimingState, ControlError>,
) {
    ui.horizontal_wrapped(|ui| {
        ui.label("V4 =");
        value(ui, w.v4, 3, "");
        eq(ui, "(18)");
        ui.label("dV4/dt =");
        value(ui, w.v4_dot, 3, "");
        eq(ui, "(20)");
        ui.label(if w.v4_dot <= 0.0 {
            "V4: decreasing"
        } else if w.v4_dot > 0.0 {
            "V4: increasing"
        } else {
            "V4: —"
        });
    });
    ui.label("the terms of (20):")
        .on_hover_text(equation_text("(20)"));
    egui::Grid::new("why-terms")
        .num_columns(3)
        .striped(true)
        .show(ui, |ui| {
            let t = &w.terms;
            for (name, x, definite) in [
                ("−k1 e1·σ(e1)", t.position, true),
                ("+k1 e1·e2", t.cross, false),
                ("−k1k2 |e2|²", t.velocity, true),
                ("−k3 |r3 × r3d|²", t.attitude, true),
                ("−k4 |e4|²", t.rate, true),
            ] {
                ui.monospace(name);
                value(ui, x, 3, "");
                let word = sign_word(x, definite);
                if !definite && x > 0.0 {
                    ui.label(RichText::new(word).color(ui.visuals().warn_fg_color));
                } else {
                    ui.label(word);
                }
                ui.end_row();
            }
        });

    let c = &w.conditions;
    ui.horizontal_wrapped(|ui| {
        ui.label("dV4/dt ≤ 0 is claimed where");
        eq(ui, "Thm 1");
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("|e1| < pmax − 1:");
        value(ui, c.e1_norm, 3, " m");
        ui.label("<");
        value(ui, c.pmax_minus_one, 3, "");
        yes_no(ui, c.e1_within);
        if !c.k2_enough {
            ui.label(RichText::new("(but k2 < 1/4)").color(ui.visuals().warn_fg_color))
                .on_hover_text(
                    "the first condition gives dV4/dt ≤ 0 only with k2 ≥ 1/4 (the paper's \
                     \"appropriate choice\" of gains, lyapunov::v4_decrease_claimed)",
                );
        }
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("|e2| < |σ(e1)|:");
        value(ui, c.e2_norm, 3, "");
        ui.label("<");
        value(ui, c.sigma_norm, 3, "");
        yes_no(ui, c.e2_below_sigma);
    });
    ui.horizontal_wrapped(|ui| {
        if c.claimed() {
            ui.label("so dV4/dt ≤ 0 here");
        } else {
            ui.label(
                RichText::new("neither holds: no claim on V4 here; V5 decreases instead")
                    .color(ui.visuals().warn_fg_color),
            );
        }
        ui.label("dV5/dt =");
        value(ui, w.v5_dot, 3, "");
        eq(ui, "(21)");
    });

    ui.horizontal_wrapped(|ui| {
        if w.saturation_active {
            ui.label("saturation: active, |σ(e1)| < |e1|");
        } else {
            ui.label("saturation: off, |σ(e1)| ≥ |e1|");
        }
        eq(ui, "(12)");
        ui.label("σ(e1) = a·e1, a =");
        value(ui, w.sigma_gain, 3, "");
    })
    .response
    .on_hover_text(format!(
        "σ caps the position error where a = pmax/(1 + |e1|) < 1, i.e. |e1| > pmax − 1 = {:.3} m \
         (saturation = {:?})",
        gains.pmax - 1.0,
        gains.saturation
    ));

    ui.horizontal_wrapped(|ui| {
        let sign = if w.thrust < 0.0 {
            "thrust: T < 0, r3 points away from r3d (pushes toward the belly)"
        } else if w.thrust > 0.0 {
            "thrust: T > 0, lifts"
        } else if w.thrust == 0.0 {
            "thrust: T = 0"
        } else {
            "thrust: —"
        };
        ui.label(sign);
        eq(ui, "(17)");
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("T =");
        value(ui, w.thrust, 2, " N");
        ui.label("= Td · r3d·r3 with Td =");
        value(ui, w.thrust_desired, 2, " N");
        eq(ui, "(14)");
        ui.label("r3d·r3 =");
        value(ui, w.alignment, 3, "");
    })
    .response
    .on_hover_text("T as applied: with rotor limits on it is the clipped value, not (17)'s");

    ui.horizontal_wrapped(|ui| match timing {
        Some(tc) => {
            let (number, path_eq, what, gain, alpha_of) = match tc.law {
                TimingLaw::BinormalVertical => ("(28)", "(23)", "ε", gains.epsilon, "min |b_z|"),
                TimingLaw::TangentVertical => ("(29)", "(24)", "kγ", gains.kgamma, "min |t_z|"),
            };
            ui.label("timing law");
            eq(ui, number);
            ui.label(format!("needs {what} < g·α:"));
            value(ui, gain, 3, "");
            ui.label("<");
            value(ui, tc.bound, 3, "");
            yes_no(ui, tc.holds);
            ui.label(format!("α = {alpha_of} ="));
            value(ui, tc.alpha, 4, "");
            eq(ui, path_eq);
        }
        None => {
            ui.label("timing law: no α condition for this controller");
        }
    });
    match now {
        Ok(ts) => timing_now(ui, &ts, gains),
        Err(e) => {
            ui.label("timing law now: —").on_hover_text(e.to_string());
        }
    }
}

/// Which regime the timing law is in at this state ([`TimingState`]).
fn timing_now(ui: &mut egui::Ui, ts: &TimingState, gains: &Gains) {
    ui.horizontal_wrapped(|ui| match ts.bump_argument {
        Some(x) => {
            if ts.bump > 0.0 {
                ui.label(
                    RichText::new(
                        "timing law now: bump active, bends d²γ/dt² so that a stays nonzero",
                    )
                    .color(ui.visuals().warn_fg_color),
                );
            } else {
                ui.label("timing law now: tracking dγ_d/dt (outside the bump)");
            }
            eq(ui, "(28)");
            ui.label("x = v3 + g r33 =");
            value(ui, x, 3, "");
            ui.label(format!(
                "(bump where |x| < ε = {:.3}), Ψε(x) =",
                gains.epsilon
            ));
            value(ui, ts.bump, 3, "");
        }
        None => {
            ui.label("timing law now: tracking dγ_d/dt plus v1 (no bump)");
            eq(ui, "(29)");
        }
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("dγ/dt − dγ_d/dt =");
        value(ui, ts.speed_error, 4, " 1/s");
    });
}

fn lee(ui: &mut egui::Ui, w: &LeeWhy) {
    ui.label(
        RichText::new(
            "This panel explains the paper's controller; under Lee's SE(3) controller it shows \
             its attitude error Ψ.",
        )
        .weak(),
    );
    ui.horizontal_wrapped(|ui| {
        ui.label("Ψ = ½ tr(I − Rc'R) =")
            .on_hover_text("Lee's attitude error function, 0 at R = Rc, 2 at its antipode");
        value(ui, w.psi, 4, "");
        ui.label("dΨ/dt = e_R·e_Ω =")
            .on_hover_text("Lee 2010, Proposition 1's identity (checked in core/tests/it/lee.rs)");
        value(ui, w.psi_dot, 4, "");
        ui.label(if w.psi_dot <= 0.0 {
            "Ψ: decreasing"
        } else if w.psi_dot > 0.0 {
            "Ψ: increasing"
        } else {
            "Ψ: —"
        });
    });
    ui.horizontal_wrapped(|ui| {
        ui.label("Ψ < 2:")
            .on_hover_text("R is not the antipode of Rc: Lee's attitude results assume Ψ(0) < 2");
        yes_no(ui, w.below_antipode());
        ui.label("|e_R| =");
        value(ui, w.e_r_norm, 4, "");
        ui.label("|e_Ω| =");
        value(ui, w.e_omega_norm, 4, " rad/s");
    });
    ui.horizontal_wrapped(|ui| {
        ui.label(if w.thrust < 0.0 {
            "thrust: f < 0 (signed: pushes toward the belly)"
        } else {
            "thrust: f ≥ 0"
        });
        ui.label("f =");
        value(ui, w.thrust, 2, " N");
        ui.label("|e_x| =");
        value(ui, w.e_x_norm, 4, " m");
    });
}

/// The collapsible "Why it converges" panel (closed by default; it reads the current sample
/// only while open).
pub fn show(ui: &mut egui::Ui, flight: &Flight) {
    egui::CollapsingHeader::new("Why it converges (V4, (20))")
        .id_salt("why-it-converges")
        .default_open(false)
        .show(ui, |ui| {
            let sim = flight.sim();
            let sample = sim.sample();
            if !sample.controlled {
                // Nothing to explain with: no number of the controller's is this state's.
                let reason = sim
                    .control_output()
                    .err()
                    .map_or_else(|| "undefined".to_owned(), |e| e.to_string());
                ui.label(format!(
                    "The controller is undefined here ({reason}): V4 and its terms are not computed at this state."
                ));
                return;
            }
            match sim.controller() {
                AnyController::Paper(c) => {
                    let w = PaperWhy::of(&c.gains, &sample);
                    let now = c.timing_state(&sim.controller_input());
                    paper(ui, &w, &c.gains, flight.timing_conditions(), now);
                }
                AnyController::Lee(_) => lee(ui, &LeeWhy::of(&sample)),
            }
        });
}

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn every_equation_number_has_its_text() {
        for (n, text) in super::EQUATIONS {
            assert!(n.starts_with('(') || n == "Thm 1", "{n}");
            assert!(text.len() > 40, "{n}: {text}");
            assert_eq!(super::equation_text(n), text);
        }
        assert_eq!(super::equation_text("(99)"), "(no description)");
    }

    #[test]
    fn small_values_keep_a_digit() {
        assert_eq!(super::fixed_or_small(-3.546e-10, 3), "-3.5e-10");
        assert_eq!(super::fixed_or_small(0.0, 3), "0.000");
        assert_eq!(super::fixed_or_small(-122.2559, 3), "-122.256");
        assert_eq!(super::fixed_or_small(0.0005, 3), "5.0e-4");
    }

    #[test]
    fn sign_words_say_which_term_has_none() {
        assert_eq!(super::sign_word(-1.0, true), "≤ 0 always");
        assert_eq!(super::sign_word(2.0, false), "no sign: positive now");
        assert_eq!(super::sign_word(-2.0, false), "no sign: not positive now");
    }
}
