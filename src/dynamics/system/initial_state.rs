//! The start of a run: every wheelset at its lateral offset, at rest relative to the track and
//! rolling at V/r0; with the elastic normal model at its static height and roll on its
//! contacts, the bodies above sunk with it (`elastic::static_pose`).

use super::*;

impl System<'_> {
    /// Initial state: centred, at rest relative to the track, rolling at V/r0, with an optional
    /// lateral offset of every wheelset. With the elastic normal model each wheelset starts at
    /// its static height and roll on the rails under it (`elastic::static_pose`, each wheel
    /// carrying half the wheelset's static load), moving with the rails' vertical and roll
    /// irregularity; where no static pose is found (a start beyond the flange) it starts at the
    /// rigid table's pose, both wheels just touching, and settles from there.
    pub fn initial_state(&self, lateral_m: f64) -> Vec<f64> {
        let loads: Vec<f64> = self.static_wheel_load_n.iter().map(|q| 2.0 * q).collect();
        let mut x = self.state_on_loads(lateral_m, &loads);
        if !self.elastic {
            return x;
        }
        // The static load share ignores what the suspension adds as the wheelset sinks onto its
        // contacts (k·δ, on a wheelset sprung from the track-following frame) and what the
        // vehicle's geometry puts on each axle: correct each wheelset's load by its vertical
        // acceleration at the start, N ← N − m·z̈, and place it again. (The Y25's residual at
        // rest, 0.45 m/s² on a bogie frame, was the frames left at z = 0 above sunk wheelsets,
        // which `state_on_loads` now lowers; with that, its largest |ẋ| at rest is below 1e-3.)
        let mut loads = loads;
        let mut dx = vec![0.0; x.len()];
        for _ in 0..3 {
            self.evaluate(&x, 0.0, &mut dx, None);
            let _ = self.take_failure();
            for (w, ws) in self.model.wheelsets.iter().enumerate() {
                if let Some(i) = self.layout.pos[ws.body][1] {
                    loads[w] -= self.model.bodies[ws.body].mass_kg * dx[i + self.layout.nq];
                }
            }
            x = self.state_on_loads(lateral_m, &loads);
        }
        x
    }

    /// The initial state with wheelset w's contacts carrying `loads_n[w]` (elastic model).
    fn state_on_loads(&self, lateral_m: f64, loads_n: &[f64]) -> Vec<f64> {
        let mut x = vec![0.0; self.layout.n];
        let mut sunk_m = 0.0;
        let nq = self.layout.nq;
        let (v, ds) = (self.speed_mps, IRREGULARITY_HALF_BASE_M);
        for (w, ws) in self.model.wheelsets.iter().enumerate() {
            let pos = self.layout.pos[ws.body];
            if let Some(i) = pos[0] {
                x[i] = lateral_m;
            }
            if !self.elastic {
                continue;
            }
            let sb = self.s0_m + self.model.bodies[ws.body].x_m;
            let [irr, irr_p, irr_m] = [0.0, ds, -ds].map(|d| self.irregularity_at(sb + d));
            let y_rel = lateral_m - irr.lateral_m;
            let load_n = loads_n[w];
            let (z, roll) = static_pose(&self.elastic_tables[w], y_rel, load_n, None)
                .unwrap_or_else(|| {
                    let sol = self.tables[w].lookup(self.tables[w].clamp_to_reach(y_rel));
                    (sol.z_m, sol.roll_rad)
                });
            let rates = [
                v * (irr_p.vertical_m - irr_m.vertical_m) / (2.0 * ds),
                v * (crosslevel_roll(&irr_p) - crosslevel_roll(&irr_m)) / (2.0 * ds),
            ];
            sunk_m += z / self.model.wheelsets.len() as f64;
            for (d, (q, rate)) in [
                (1, (z + irr.vertical_m, rates[0])),
                (2, (roll + crosslevel_roll(&irr), rates[1])),
            ] {
                if let Some(i) = pos[d] {
                    x[i] = q;
                    x[i + nq] = rate;
                }
            }
        }
        // The bodies above sink with the wheelsets (the mean static approach), so every spring
        // starts at its static deflection.
        for b in 0..self.model.bodies.len() {
            let is_wheelset = self.model.wheelsets.iter().any(|ws| ws.body == b);
            if let (false, Some(i)) = (is_wheelset, self.layout.pos[b][1]) {
                x[i] = sunk_m;
            }
        }
        x
    }
}
