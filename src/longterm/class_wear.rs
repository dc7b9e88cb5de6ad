//! Methods I–IV (SPEC §7): the dynamics once, on the initial profiles; each iteration evaluates
//! every class of the time history on the current profiles (contact searched at the class's
//! Y, loads shared by Hertz approach, the class's kinematics), weighted by its count.

use super::*;

impl WearRun {
    /// Methods I–IV and real-time: the dynamics on the initial profiles, once per session.
    pub(super) fn prepare(&mut self, progress: &mut dyn FnMut(f64)) -> Result<(), LongtermError> {
        if self.history.is_some() {
            return Ok(());
        }
        let (it, dist) = (self.state.iteration, self.state.distance_m());
        if it > 0 {
            let w = Self::wheelsets(&self.sc, &self.initial)?;
            Self::set_fresh(&mut self.sc, w, it, dist, true)?;
        }
        let h = self.dynamics(progress, 0).map(|(h, _, _)| h);
        if it > 0 {
            let cur: Vec<[Profile; 2]> = self
                .sc
                .wheels
                .iter()
                .zip(&self.state.current)
                .map(|(_, p)| Ok([p[0].profile()?, p[1].profile()?]))
                .collect::<Result<_, LongtermError>>()?;
            let w = Self::wheelsets(&self.sc, &cur)?;
            Self::set_fresh(&mut self.sc, w, it, dist, false)?;
        }
        let h = h?;
        let o = &self.state.options;
        self.classes = (0..self.sc.wheels.len())
            .map(|w| build_classes(&h, w, o.method, &o.classes, o.speed_mps))
            .collect();
        self.history = Some(h);
        Ok(())
    }

    /// Methods I–IV: each class on the current profiles, weighted by its count.
    pub(super) fn accumulate_classes(
        &mut self,
    ) -> Result<Vec<[WearAccumulator; 2]>, LongtermError> {
        let mut accs = self.accumulators()?;
        // Taken out of `self` while `add` borrows it mutably.
        let classes = std::mem::take(&mut self.classes);
        let result = self.add_classes(&classes, &mut accs);
        self.classes = classes;
        let class_wear = result?;
        if let Some(h) = &self.history {
            let o = &self.state.options;
            let of: Vec<Vec<usize>> = (0..self.classes.len())
                .map(|w| crate::longterm::classes::class_of_samples(h, w, o.method, &o.classes))
                .collect();
            let counts: Vec<Vec<usize>> = self
                .classes
                .iter()
                .map(|cs| cs.iter().map(|c| c.count).collect())
                .collect();
            self.lap = Some(LapTrace::from_classes(h, &of, &class_wear, &counts));
        }
        Ok(accs)
    }

    /// The wear of every class of every wheelset into `accs`, and what each class did (per
    /// wheelset, class, side). Each class's contact is found directly at its Y, warm-started
    /// from the centre table's row nearest to it (the sweep's solution there, or its end row).
    #[allow(clippy::needless_range_loop)] // side indexes accumulators, profiles and wheels alike
    pub(super) fn add_classes(
        &mut self,
        classes: &[Vec<ClassState>],
        accs: &mut [[WearAccumulator; 2]],
    ) -> Result<Vec<Vec<[SampleWear; 2]>>, LongtermError> {
        let mut done: Vec<Vec<[SampleWear; 2]>> = classes
            .iter()
            .map(|cs| vec![[SampleWear::default(); 2]; cs.len()])
            .collect();
        let n: usize = classes
            .first()
            .map_or(0, |c| c.iter().map(|c| c.count).sum());
        let d = self.state.lap_m / n.max(1) as f64;
        for (w, cs) in classes.iter().enumerate() {
            let mut search = self.contact_search(w, &self.sc.wheels[w])?;
            for (ci, c) in cs.iter().enumerate() {
                let guess = self.sc.tables[w].lookup(c.y_rel_m);
                let at = format!("class at Y = {:.3} mm", c.y_rel_m * 1e3);
                let sol = search
                    .solve(c.y_rel_m, 0.0, Some((guess.z_m, guess.roll_rad)))
                    .map_err(|e| {
                        self.wheel_err(w, 0, format!("contact search at the {at}: {e}"))
                    })?;
                for side in 0..2 {
                    let wc = sol.wheel(if side == 0 { Side::Left } else { Side::Right });
                    let cands = from_search(wc, &self.pw.material)
                        .map_err(|e| self.wheel_err(w, side, e))?;
                    let pts = loaded_points(side, &cands, c.wheel_load_n[side], &c.motion, sol.y_m);
                    for p in pts.iter().flatten() {
                        let pwr = self
                            .add(&mut accs[w][side], w, side, p, d * c.count as f64, 0.0)
                            .map_err(|e| match e {
                                LongtermError::Wheel {
                                    iteration,
                                    distance_km,
                                    wheel,
                                    what,
                                } => LongtermError::Wheel {
                                    iteration,
                                    distance_km,
                                    wheel,
                                    what: format!("{at}: {what}"),
                                },
                                other => other,
                            })?;
                        done[w][ci][side].add(self.pw.last_friction_work_n(), pwr.mass_mg);
                    }
                }
            }
        }
        Ok(done)
    }
}
