//! A scenario: a vehicle model placed on a track — its wheel profiles per wheelset, the rails
//! the track names, the irregularities, one geometry table per wheelset (shared building work
//! when wheelsets carry identical profiles), and the contact model. The closed wear loop replaces
//! the wheel profiles and rebuilds the tables (warm-started) between dynamics runs.

use super::System;
use crate::contact::{Material, TangentialModel};
use crate::geometry::{GeometryError, GeometryTable, RailPair, TableOptions, WheelsetProfiles};
use crate::profile::{Profile, ProfileKind};
use crate::track::{Irregularity, Track};
use crate::vehicle::Model;
use crate::vehicle::NormalModel;
use crate::wheel_rail::elastic_table::{ElasticTable, ElasticTableError};
use crate::wheel_rail::rigid::ContactModel;
use crate::wheel_rail::rigid_table::ContactTable;

/// Errors setting up a scenario.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// A profile could not be read.
    #[error("wheelset {wheelset}: {source}")]
    Profile {
        /// Wheelset (1-based).
        wheelset: usize,
        /// Underlying error.
        source: crate::profile::ProfileError,
    },
    /// The rail profile could not be read.
    #[error("rail profile: {0}")]
    Rail(crate::profile::ProfileError),
    /// Contact geometry failed.
    #[error("wheelset {wheelset}: {source}")]
    Geometry {
        /// Wheelset (1-based).
        wheelset: usize,
        /// Underlying error.
        source: GeometryError,
    },
    /// Contact settings are invalid.
    #[error("contact settings: {0}")]
    Contact(#[from] crate::contact::ContactError),
    /// Speed out of range.
    #[error("speed must be in (0, 120] m/s, got {0} m/s")]
    Speed(f64),
    /// The elastic normal model was asked for without one elastic table per wheelset.
    #[error(
        "the elastic normal model needs one elastic table per wheelset ({wheelsets}), got {tables}"
    )]
    ElasticTables {
        /// Wheelsets of the model.
        wheelsets: usize,
        /// Elastic tables given.
        tables: usize,
    },
    /// The elastic contact table failed.
    #[error("wheelset {wheelset}: {source}")]
    Elastic {
        /// Wheelset (1-based).
        wheelset: usize,
        /// Underlying error.
        source: ElasticTableError,
    },
    /// The tables were built near the centre only (`set_wheels_near_centre`).
    #[error(
        "the contact tables cover ±{y_max_mm} mm only (built for a wear method that does not run \
         the dynamics); the dynamics needs ±{needed_mm} mm"
    )]
    PartialTables {
        /// Half-range of the tables built (mm).
        y_max_mm: f64,
        /// Half-range the dynamics needs (mm).
        needed_mm: f64,
    },
}

/// Vehicle, track, irregularities, contact geometry and contact model.
pub struct Scenario {
    /// The vehicle model.
    pub model: Model,
    /// The track.
    pub track: Track,
    /// Irregularities (None: ideal track).
    pub irregularity: Option<Irregularity>,
    /// Rails.
    pub rails: RailPair,
    /// Wheel profiles per wheelset.
    pub wheels: Vec<WheelsetProfiles>,
    /// Geometry table per wheelset.
    pub tables: Vec<GeometryTable>,
    /// Contact tables (geometry + Hertz) the equations of motion read.
    pub contact_tables: Vec<ContactTable>,
    /// Elastic contact tables (`contact.normal_model = "elastic"`, full-range tables only; else
    /// empty).
    pub elastic_tables: Vec<ElasticTable>,
    /// Contact model.
    pub contact: ContactModel,
    /// Table options.
    pub table_options: TableOptions,
}

impl Scenario {
    /// Reads the wheel profiles of `model`, the rails of `track`, and builds the tables.
    pub fn new(
        model: Model,
        track: Track,
        irregularity: Option<Irregularity>,
        table_options: TableOptions,
    ) -> Result<Self, ScenarioError> {
        let rail = Profile::builtin_or_file(track.rail_profile_spec(), ProfileKind::Rail)
            .map_err(ScenarioError::Rail)?;
        let rails = RailPair::new(
            rail.clone(),
            rail,
            track.rail_inclination_rad(),
            track.gauge_m(),
        )
        .map_err(|source| ScenarioError::Geometry {
            wheelset: 0,
            source,
        })?;
        let r0 = model.wheelsets.first().map_or(0.46, |w| w.nominal_radius_m);
        let mut wheels = Vec::with_capacity(model.wheelsets.len());
        for (w, (l, r)) in model.wheel_profiles.iter().enumerate() {
            let read = |spec: &str| {
                Profile::builtin_or_file(spec, ProfileKind::Wheel).map_err(|source| {
                    ScenarioError::Profile {
                        wheelset: w + 1,
                        source,
                    }
                })
            };
            let wp = WheelsetProfiles::new(read(l)?, read(r)?, model.flange_back_m, r0).map_err(
                |source| ScenarioError::Geometry {
                    wheelset: w + 1,
                    source,
                },
            )?;
            wheels.push(wp);
        }
        let material = Material::new(model.contact.youngs_modulus_pa, model.contact.poisson_ratio)?;
        let tm = TangentialModel::from_name(&model.contact.creep_model)?;
        let contact = ContactModel::new(
            material,
            model.contact.friction_coefficient,
            tm,
            model.contact.dynamics_grid,
        )?;
        let mut s = Self {
            model,
            track,
            irregularity,
            rails,
            wheels: Vec::new(),
            tables: Vec::new(),
            contact_tables: Vec::new(),
            elastic_tables: Vec::new(),
            contact,
            table_options,
        };
        s.set_wheels(wheels)?;
        Ok(s)
    }

    /// Replaces the wheel profiles and rebuilds the tables; a wheelset whose profiles equal an
    /// earlier one's copies that table instead of recomputing it.
    pub fn set_wheels(&mut self, wheels: Vec<WheelsetProfiles>) -> Result<(), ScenarioError> {
        let opts = self.table_options;
        self.set_wheels_over(wheels, &opts)
    }

    /// As [`Self::set_wheels`], taking `other`'s tables when `other` built them from the same
    /// inputs — these profiles, the same rails, table options, material and normal model — so
    /// that they are a copy of the same deterministic build, bit for bit; otherwise builds them.
    /// The cases of a mixed closed loop share the current profiles: one build serves all.
    pub fn set_wheels_like(
        &mut self,
        wheels: Vec<WheelsetProfiles>,
        other: &Scenario,
    ) -> Result<(), ScenarioError> {
        let same_inputs = other.wheels == wheels
            && other.rails == self.rails
            && other.table_options == self.table_options
            && other.contact.material == self.contact.material
            && other.model.contact.normal_model == self.model.contact.normal_model
            && other.tables.len() == wheels.len()
            && other
                .tables
                .iter()
                .all(|t| t.options() == &other.table_options);
        if !same_inputs {
            return self.set_wheels(wheels);
        }
        self.tables = other.tables.clone();
        self.contact_tables = other.contact_tables.clone();
        self.elastic_tables = other.elastic_tables.clone();
        self.wheels = wheels;
        Ok(())
    }

    /// As [`Self::set_wheels`], with tables over ±`y_max_m` only (clamped to the full range,
    /// rounded up to a whole row). For strategies that do not run the dynamics on these profiles
    /// (the statistical wear methods need the geometry only near the centre, for the equivalent
    /// conicity): the rows are those of the full table at the same Y bit for bit (the table is
    /// swept from Y = 0 outward), and [`Self::system`] refuses to run on such tables.
    pub fn set_wheels_near_centre(
        &mut self,
        wheels: Vec<WheelsetProfiles>,
        y_max_m: f64,
    ) -> Result<(), ScenarioError> {
        let mut opts = self.table_options;
        let rows = (y_max_m / opts.step_m).ceil().max(1.0);
        opts.y_max_m = (rows * opts.step_m).min(opts.y_max_m);
        self.set_wheels_over(wheels, &opts)
    }

    fn set_wheels_over(
        &mut self,
        wheels: Vec<WheelsetProfiles>,
        opts: &TableOptions,
    ) -> Result<(), ScenarioError> {
        let mut tables: Vec<GeometryTable> = Vec::with_capacity(wheels.len());
        for (w, wp) in wheels.iter().enumerate() {
            if let Some(k) = wheels[..w].iter().position(|o| o == wp) {
                let t = tables[k].clone();
                tables.push(t);
                continue;
            }
            let table = match self.tables.get_mut(w).filter(|t| t.options() == opts) {
                Some(old) => {
                    let mut t = old.clone();
                    t.rebuild(wp).map_err(|source| ScenarioError::Geometry {
                        wheelset: w + 1,
                        source,
                    })?;
                    t
                }
                None => GeometryTable::build(wp, &self.rails, opts).map_err(|source| {
                    ScenarioError::Geometry {
                        wheelset: w + 1,
                        source,
                    }
                })?,
            };
            tables.push(table);
        }
        self.contact_tables = tables
            .iter()
            .map(|t| ContactTable::new(t, &self.contact.material))
            .collect::<Result<_, _>>()?;
        // The elastic tables, for the dynamics only (full-range tables): a wheelset whose
        // profiles equal an earlier one's shares its table.
        let mut elastic: Vec<ElasticTable> = Vec::new();
        if self.model.contact.normal_model == NormalModel::Elastic && opts == &self.table_options {
            for (w, wp) in wheels.iter().enumerate() {
                let t = match wheels[..w].iter().position(|o| o == wp) {
                    Some(k) => elastic[k].clone(),
                    None => ElasticTable::build(wp, &self.rails, opts, &self.contact.material)
                        .map_err(|source| ScenarioError::Elastic {
                            wheelset: w + 1,
                            source,
                        })?,
                };
                elastic.push(t);
            }
        }
        self.elastic_tables = elastic;
        self.wheels = wheels;
        self.tables = tables;
        Ok(())
    }

    /// The ODE system at speed V (m/s), starting at s0 (m).
    pub fn system(&self, speed_mps: f64, s0_m: f64) -> Result<System<'_>, ScenarioError> {
        if !(speed_mps > 0.0 && speed_mps <= 120.0) {
            return Err(ScenarioError::Speed(speed_mps));
        }
        if let Some(t) = self
            .tables
            .iter()
            .find(|t| t.options() != &self.table_options)
        {
            return Err(ScenarioError::PartialTables {
                y_max_mm: t.options().y_max_m * 1e3,
                needed_mm: self.table_options.y_max_m * 1e3,
            });
        }
        System::new(
            &self.model,
            &self.track,
            self.irregularity.as_ref(),
            &self.contact_tables,
            &self.elastic_tables,
            self.contact.clone(),
            speed_mps,
            s0_m,
        )
    }
}
