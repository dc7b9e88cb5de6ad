//! The right-hand side's stages (module doc of `system`): track lookup, body kinematics (the
//! wheelset's height and roll from the rigid table, or its own states with the elastic normal
//! model, relative to the rails and their irregularities), suspension forces, wheel–rail forces,
//! accelerations; with `record`, the per-wheelset detail for the time history.

// Index loops over fixed-size coordinate arrays read clearer than zipped iterators here.
#![allow(clippy::needless_range_loop)]

use super::*;

impl System<'_> {
    /// Evaluates the right-hand side; with `record`, also returns the per-wheelset detail.
    pub fn evaluate(
        &self,
        x: &[f64],
        t: f64,
        dx: &mut [f64],
        mut record: Option<&mut Vec<WheelsetState>>,
    ) {
        let mut c = self.counters.get();
        c.rhs_evaluations += 1;
        // Stage clock: on a sampled evaluation, `lap!(k)` books the time since the last lap.
        let timed = record.is_none() && c.rhs_evaluations.is_multiple_of(STAGE_SAMPLE_EVERY);
        let mut stage_t = timed.then(Instant::now);
        let mut stages = [0.0; RHS_STAGES];
        macro_rules! lap {
            ($k:expr) => {
                if let Some(t0) = stage_t {
                    let now = Instant::now();
                    stages[$k] = (now - t0).as_secs_f64();
                    stage_t = Some(now);
                }
            };
        }
        let m = self.model;
        let l = &self.layout;
        let v = self.speed_mps;
        let g = GRAVITY_M_S2;
        let nb = m.bodies.len();
        // Stage 1–2: track and body kinematics. Fixed-size stack arrays.
        const MAXB: usize = MAX_BODIES;
        self.refresh_track(t);
        lap!(0);
        let at = self.at_t.borrow();
        let tp = &at.body[..];
        let mut pose = [[0.0; NDOF]; MAXB];
        let mut vel = [[0.0; NDOF]; MAXB];
        let mut gf = [[0.0; NDOF]; MAXB];
        for b in 0..nb.min(MAXB) {
            for d in 0..NDOF {
                if let Some(i) = l.pos[b][d] {
                    pose[b][d] = x[i];
                    vel[b][d] = x[i + l.nq];
                }
            }
        }
        let pinned = self.pinned.get();
        let mut geometry_memo = self.geometry_memo.borrow_mut();
        let mut force_memo = self.force_memo.borrow_mut();
        let mut geo = self.geo.borrow_mut();
        geo.clear();
        for (w, ws) in m.wheelsets.iter().enumerate() {
            let b = ws.body;
            let [irr, irr_p, irr_m] = at.irregularity[w];
            // Irregularity rates by central differences over ±0.5 m: the rigid wheelset follows
            // the rails, and wavelengths below ~1 m are filtered by the contact and pad
            // stiffness that a rigid model lacks.
            let ds = IRREGULARITY_HALF_BASE_M;
            let y_rel = pose[b][0] - irr.lateral_m;
            let ydot_rel = vel[b][0] - v * (irr_p.lateral_m - irr_m.lateral_m) / (2.0 * ds);
            let table = &self.tables[w];
            // A NaN state is rejected here, before the table (whose lookup would read NaN as
            // its first row, the −15 mm flange): one compare on the hot path.
            if y_rel.is_nan() {
                self.fail(RhsFailure::NonFinite);
            } else if !table.reaches(y_rel) {
                self.fail(RhsFailure::BeyondFlange {
                    wheelset: w,
                    y_m: y_rel,
                });
            }
            let y_key = y_rel.to_bits();
            let sol = if self.elastic && record.is_none() {
                // The elastic contact does not read the rigid table: only a recorded sample
                // carries its row (`WheelsetState::geometry`).
                self.centre_samples[w]
            } else if let Some(sol) = geometry_memo.reusable(w, &y_key, pinned) {
                *sol
            } else {
                let sol = table.lookup(y_rel);
                if pinned {
                    geometry_memo.put(w, y_key, sol);
                }
                sol
            };
            let (dz_dy, droll_dy) = (sol.dz_dy, sol.droll_dy);
            let cl = crosslevel_roll;
            let rail_z_rate = v * (irr_p.vertical_m - irr_m.vertical_m) / (2.0 * ds);
            let rail_roll_rate = v * (cl(&irr_p) - cl(&irr_m)) / (2.0 * ds);
            // Elastic: height and roll are the wheelset's own states, taken relative to the
            // rails under it in stage 4. Rigid: they follow the table and the rails.
            let rel = if self.elastic {
                RelativePose {
                    y_m: y_rel,
                    z_m: pose[b][1] - irr.vertical_m,
                    roll_rad: pose[b][2] - cl(&irr),
                    y_rate_mps: ydot_rel,
                    z_rate_mps: vel[b][1] - rail_z_rate,
                    roll_rate_rad_s: vel[b][2] - rail_roll_rate,
                }
            } else {
                pose[b][1] = sol.z_m + irr.vertical_m;
                pose[b][2] = sol.roll_rad + cl(&irr);
                vel[b][1] = dz_dy * ydot_rel + rail_z_rate;
                vel[b][2] = droll_dy * ydot_rel + rail_roll_rate;
                RelativePose::default()
            };
            let zdd =
                v * v * (irr_p.vertical_m - 2.0 * irr.vertical_m + irr_m.vertical_m) / (ds * ds);
            let rdd = v * v * (cl(&irr_p) - 2.0 * cl(&irr) + cl(&irr_m)) / (ds * ds);
            geo.push(WheelsetGeo {
                sol,
                zdd,
                rdd,
                ydot_rel,
                y_rel,
                rel,
            });
        }
        lap!(1);
        // Stage 3: suspension forces and the rates of the friction states.
        // The friction elements' forces, for the record only (not zeroed per right-hand side).
        let mut friction = record
            .is_some()
            .then_some([[[0.0; MAX_FRICTION_STATES]; 3]; MAX_ELEMENTS]);
        let clean = if pinned { 0 } else { self.clean_elements.get() };
        let mut element_memo = self.element_memo.borrow_mut();
        for (ie, e) in m.elements.iter().enumerate().take(MAX_ELEMENTS) {
            let ta = match e.a {
                Attach::Ground => None,
                Attach::Body(a) => Some(a),
            };
            let idx = l.friction[ie];
            let q = idx.map(|i| i.map_or(0.0, |i| x[i]));
            let tpp = match (self.element_track_body[ie], &at.element[ie]) {
                (Some(b), _) => &tp[b],
                (None, Some(p)) => p,
                (None, None) => unreachable!("refresh_track looks up every element off a body"),
            };
            let out = if ie < u32::BITS as usize && clean >> ie & 1 == 1 {
                element_memo[ie]
            } else {
                element_load(e, m, ta, &pose, &vel, tp, tpp, v, q)
            };
            if pinned {
                element_memo[ie] = out;
            }
            for (j, i) in idx.iter().enumerate() {
                if let Some(i) = i {
                    dx[*i] = out.state_rate[j];
                }
            }
            if let Some(f) = friction.as_mut() {
                f[ie] = [out.friction, out.friction_elastic, out.friction_bound];
            }
            apply(&mut gf, m, e.b, e.point_m, out.force_n, out.moment_nm, 1.0);
            if let Some(a) = ta {
                apply(&mut gf, m, a, e.point_m, out.force_n, out.moment_nm, -1.0);
            }
        }
        // Gravity and centrifugal pseudo-forces; loads carried by the ground.
        for (b, body) in m.bodies.iter().enumerate().take(nb) {
            let (sphi, cphi) = tp[b].cant_rad.sin_cos();
            let k = tp[b].curvature_1_per_m;
            gf[b][0] += body.mass_kg * (g * sphi - v * v * k * cphi);
            gf[b][1] -= body.mass_kg * (g * cphi + v * v * k * sphi);
        }
        for cl in &m.carried {
            let b = cl.body;
            let (sphi, cphi) = tp[b].cant_rad.sin_cos();
            let k = tp[b].curvature_1_per_m;
            let fy = cl.mass_kg * (g * sphi - v * v * k * cphi);
            gf[b][0] += fy;
            gf[b][1] -= cl.mass_kg * (g * cphi + v * v * k * sphi);
            gf[b][2] -= (cl.height_m - m.bodies[b].height_m) * fy;
        }
        lap!(2);
        // Stage 4: wheel–rail forces.
        let mut spin_acc = [0.0; MAXB];
        let mut scratch = self.scratch.borrow_mut();
        let mut wheels_out = self.wheels.borrow_mut();
        for (w, ws) in m.wheelsets.iter().enumerate() {
            let b = ws.body;
            let WheelsetGeo {
                ref sol,
                zdd,
                rdd,
                ydot_rel,
                y_rel,
                rel,
            } = geo[w];
            let body = &m.bodies[b];
            let spin = v / ws.nominal_radius_m + x[l.spin[w]];
            let motion = WheelsetMotion {
                speed_mps: v,
                y_m: pose[b][0],
                // Creepages see the motion relative to the rails (alignment irregularity).
                y_rate_mps: ydot_rel,
                z_rate_mps: vel[b][1],
                yaw_rad: pose[b][4],
                yaw_rate_rad_s: vel[b][4],
                roll_rate_rad_s: vel[b][2],
                spin_rad_s: spin,
                curvature_1_per_m: tp[b].curvature_1_per_m,
            };
            let omega_z = vel[b][4] + v * tp[b].curvature_1_per_m;
            let loads = WheelsetLoads {
                fz_n: gf[b][1],
                mx_nm: gf[b][2],
                inertia_z_n: body.mass_kg * zdd,
                inertia_roll_nm: body.inertia_kg_m2[0] * rdd
                    - ws.spin_inertia_kg_m2 * spin * omega_z,
            };
            // The elastic forces depend on the pose relative to the rails instead of the loads.
            let [k0, k1, k2, k3] = if self.elastic {
                [rel.z_m, rel.roll_rad, rel.z_rate_mps, rel.roll_rate_rad_s]
            } else {
                [
                    loads.fz_n,
                    loads.mx_nm,
                    loads.inertia_z_n,
                    loads.inertia_roll_nm,
                ]
            };
            let force_key = key([
                y_rel,
                motion.speed_mps,
                motion.y_m,
                motion.y_rate_mps,
                motion.z_rate_mps,
                motion.yaw_rad,
                motion.yaw_rate_rad_s,
                motion.roll_rate_rad_s,
                motion.spin_rad_s,
                motion.curvature_1_per_m,
                k0,
                k1,
                k2,
                k3,
            ]);
            let reuse = force_memo.reusable(w, &force_key, pinned).is_some();
            let fresh = (!reuse).then(|| {
                if self.elastic {
                    solve_wheelset_elastic(
                        &self.elastic_tables[w],
                        &rel,
                        &motion,
                        &self.contact,
                        &mut scratch[w],
                        &mut wheels_out[w],
                    )
                } else {
                    solve_wheelset(
                        sol,
                        sol.y_m,
                        &motion,
                        &loads,
                        self.static_wheel_load_n[w],
                        &self.contact,
                        &mut scratch[w],
                        &mut wheels_out[w],
                    )
                }
            });
            if let (true, Some(Ok(()))) = (pinned, &fresh) {
                force_memo.put(w, force_key, wheels_out[w]);
            }
            let forces = match &fresh {
                None => {
                    c.contact_reuses += 1;
                    Ok(force_memo.value(w))
                }
                Some(Ok(())) => {
                    let wheels = &wheels_out[w];
                    c.contact_patches += wheels.iter().map(|w| w.n as u64).sum::<u64>();
                    Ok(wheels)
                }
                Some(Err(failure)) => Err(failure),
            };
            match forces {
                Ok(wheels) => {
                    for wr in wheels {
                        gf[b][0] += wr.force_n[1];
                        gf[b][4] += wr.moment_nm[2];
                        spin_acc[w] += wr.axle_torque_nm;
                        if self.elastic {
                            gf[b][1] += wr.force_n[2];
                            gf[b][2] += wr.moment_nm[0];
                        }
                    }
                    // Gyroscopic roll moment of the spinning wheelset yawing at ω_z (the rigid
                    // model's roll balance carries the same term in `inertia_roll_nm`).
                    if self.elastic {
                        gf[b][2] += ws.spin_inertia_kg_m2 * spin * omega_z;
                    }
                    // Gyroscopic yaw moment of the spinning wheelset rolling at θ̇.
                    gf[b][4] -= ws.spin_inertia_kg_m2 * spin * vel[b][2];
                    spin_acc[w] /= ws.spin_inertia_kg_m2;
                    if let (Some(rec), Some(friction)) = (record.as_deref_mut(), &friction) {
                        let pick = |k: usize| {
                            std::array::from_fn(|side| {
                                self.axleboxes[w][side].map_or([0.0; 3], |ie| friction[ie][k])
                            })
                        };
                        let (bogie_yaw_rel_rad, bowl_friction_ratio) = match self.bowls[w] {
                            Some([ie, bogie, car]) => {
                                let dx = m.bodies[bogie].x_m - m.bodies[car].x_m;
                                let k =
                                    0.5 * (tp[bogie].curvature_1_per_m + tp[car].curvature_1_per_m);
                                let f = friction[ie];
                                let ratio = (f[2][0] > 0.0).then(|| f[0][0].abs() / f[2][0]);
                                (Some(pose[bogie][4] - pose[car][4] + k * dx), ratio)
                            }
                            None => (None, None),
                        };
                        rec.push(WheelsetState {
                            bogie_yaw_rel_rad,
                            bowl_friction_ratio,
                            axlebox_friction_n: pick(0),
                            axlebox_friction_elastic_n: pick(1),
                            axlebox_friction_bound_n: pick(2),
                            y_m: pose[b][0],
                            yaw_rad: pose[b][4],
                            y_rel_m: sol.y_m,
                            spin_rad_s: spin,
                            motion,
                            geometry: *sol,
                            wheels: *wheels,
                            elastic: self.elastic,
                        });
                    }
                }
                Err(failure) => self.fail(RhsFailure::Contact {
                    wheelset: w,
                    failure: failure.clone(),
                }),
            }
        }
        lap!(3);
        // Stage 5: accelerations.
        for (b, body) in m.bodies.iter().enumerate().take(nb) {
            for d in 0..NDOF {
                if let Some(i) = l.pos[b][d] {
                    dx[i] = x[i + l.nq];
                    let mut acc = gf[b][d] / body.inertia_for(d);
                    if d == 4 {
                        acc -= v * v * tp[b].dcurvature_ds_1_per_m2;
                    }
                    dx[i + l.nq] = acc;
                }
            }
        }
        for w in 0..m.wheelsets.len() {
            dx[l.spin[w]] = spin_acc[w];
        }
        if dx.iter().any(|d| !d.is_finite()) {
            self.fail(RhsFailure::NonFinite);
            dx.iter_mut().for_each(|d| {
                if !d.is_finite() {
                    *d = 0.0
                }
            });
        }
        if let Some(t0) = stage_t {
            stages[4] = t0.elapsed().as_secs_f64();
        }
        if timed {
            let mut sum = self.stage_seconds.get();
            for (a, b) in sum.iter_mut().zip(stages) {
                *a += b;
            }
            self.stage_seconds.set(sum);
        }
        self.counters.set(c);
    }

    /// The per-wheelset detail (contacts, loads, creepages) at state x and time t.
    pub fn detail(&self, x: &[f64], t: f64) -> Vec<WheelsetState> {
        let mut dx = vec![0.0; x.len()];
        let mut rec = Vec::with_capacity(self.model.wheelsets.len());
        self.evaluate(x, t, &mut dx, Some(&mut rec));
        rec
    }
}
