//! The real-time method (SPEC §7): the history of the one dynamics pass replayed sample by
//! sample, each sample's contact searched directly on the current profiles at its Y and the
//! profile updated after every sample; one iteration is one lap.

use super::*;

impl WearRun {
    /// Real-time: replays the history sample by sample on the current profiles.
    pub(super) fn real_time_lap(
        &mut self,
        progress: &mut dyn FnMut(f64),
        start: Instant,
    ) -> Result<&EvolutionRow, LongtermError> {
        let h = self.history.take().expect("prepared");
        let wear = Instant::now();
        let r = self.real_time_samples(&h, progress);
        // Real-time updates the profile after every sample: the wear and the updates together.
        self.state.stage_s.wear_s += wear.elapsed().as_secs_f64();
        self.history = Some(h);
        let (new, frac) = r?;
        let steps: Vec<[f64; 2]> = new
            .iter()
            .enumerate()
            .map(|(w, p)| {
                let d = |side: usize| wear_depth(self.profile(w, side), &p[side]).max_depth_m;
                [d(0), d(1)]
            })
            .collect();
        self.finish_update(new, frac, &steps, start)
    }

    /// A direct contact search of wheelset `w` on the profiles `wp`, with the options of the
    /// geometry tables.
    pub(super) fn contact_search(
        &self,
        w: usize,
        wp: &WheelsetProfiles,
    ) -> Result<ContactSearch, LongtermError> {
        let mut opts = self.sc.table_options.search;
        opts.second_point_tol_m = self.sc.table_options.second_point_tol_m;
        ContactSearch::new(wp, &self.sc.rails, &opts)
            .map_err(|e| self.wheel_err(w, 0, format!("contact search setup: {e}")))
    }

    /// [`Self::contact_search`] of wheelset `w` with the profiles `p` (left, right).
    pub(super) fn contact_search_with(
        &self,
        w: usize,
        p: &[Profile; 2],
    ) -> Result<ContactSearch, LongtermError> {
        let wp = self.sc.wheels[w]
            .with_profiles(p[0].clone(), p[1].clone())
            .map_err(|e| LongtermError::Invalid(e.to_string()))?;
        self.contact_search(w, &wp)
    }

    #[allow(clippy::needless_range_loop)] // side indexes accumulators, profiles and wheels alike
    pub(super) fn real_time_samples(
        &mut self,
        h: &TimeHistory,
        progress: &mut dyn FnMut(f64),
    ) -> Result<(Vec<[Profile; 2]>, f64), LongtermError> {
        let frac = self.state.laps_left().min(1.0);
        let n = h.samples.len();
        let d = self.state.lap_m / n as f64 * frac;
        let v = self.state.options.speed_mps;
        let nw = self.sc.wheels.len();
        let mut profiles: Vec<[Profile; 2]> = (0..nw)
            .map(|w| [self.profile(w, 0).clone(), self.profile(w, 1).clone()])
            .collect();
        let mut searches = (0..nw)
            .map(|w| self.contact_search_with(w, &profiles[w]))
            .collect::<Result<Vec<_>, _>>()?;
        let mut warm: Vec<Option<(f64, f64)>> = vec![None; nw];
        let dy = self.state.options.grid_dy_m;
        let uo = self.update_options(1.0);
        let mut trace = LapTrace::of_history(h, 2 * nw, frac);
        for (k, s) in h.samples.iter().enumerate() {
            for w in 0..nw {
                let ws = &s.wheelsets[w];
                let sol = searches[w].solve(ws.y_rel_m, 0.0, warm[w]).map_err(|e| {
                    self.wheel_err(w, 0, format!("contact search at s = {:.1} m: {e}", s.s_m))
                })?;
                warm[w] = Some((sol.z_m, sol.roll_rad));
                let motion = motion_of(ws, v);
                let mut changed = false;
                for side in 0..2 {
                    let wc = sol.wheel(if side == 0 { Side::Left } else { Side::Right });
                    let cands = from_search(wc, &self.pw.material)
                        .map_err(|e| self.wheel_err(w, side, e))?;
                    let pts =
                        loaded_points(side, &cands, ws.wheels[side].normal_n(), &motion, sol.y_m);
                    if pts.iter().all(Option::is_none) {
                        continue;
                    }
                    let prof = &profiles[w][side];
                    let mut acc = WearAccumulator::new(prof, dy)
                        .map_err(|e| self.wheel_err(w, side, e.to_string()))?;
                    for p in pts.iter().flatten() {
                        let pwr = self.pw.add(&mut acc, prof, side, p, d, v).map_err(|e| {
                            self.wheel_err(w, side, format!("at s = {:.1} m: {e}", s.s_m))
                        })?;
                        trace.wheels[2 * w + side][k]
                            .add(self.pw.last_friction_work_n(), pwr.mass_mg);
                    }
                    if acc.mass_mg() > 0.0 {
                        let (np, _) = update_profile(prof, &acc, &uo)
                            .map_err(|e| self.wheel_err(w, side, e.to_string()))?;
                        profiles[w][side] = np;
                        changed = true;
                    }
                }
                if changed {
                    searches[w] = self.contact_search_with(w, &profiles[w])?;
                }
            }
            if k % 64 == 0 {
                progress(k as f64 / n as f64);
            }
        }
        progress(1.0);
        self.lap = Some(trace);
        Ok((profiles, frac))
    }
}
