//! One trust-region step of a subproblem: incumbent, local models, the step QP, and the
//! radius update by the ratio test.

use rand::Rng;
use rand_chacha::ChaCha8Rng;
use serde::de::DeserializeOwned;
use serde::Serialize;

use super::{MultiObjectiveTrustRegion, Pending};
use crate::optimise::evaluation::Design;
use crate::optimise::model::fit_models;
use crate::optimise::scalarise::{
    project_admissible, Penalty, Scaling, TrustRegion, CONSTRAINT_BACKOFF, MAX_CONSTRAINT_BACKOFF,
};

impl<D: Clone + Send + Sync + Serialize + DeserializeOwned> MultiObjectiveTrustRegion<D> {
    /// The designs subproblem `s` asks for: its step (`true`) and possibly a geometry
    /// point (`false`).
    pub(super) fn propose(
        &mut self,
        s: usize,
        scaling: &Scaling,
        rng: &mut ChaCha8Rng,
    ) -> Vec<(Design, bool)> {
        let penalty = self.settings.penalty;
        let sub = self.subproblems[s].clone();
        let c = sub.category;
        let cat = &self.categories[c];
        let n = cat.dimension();
        // Incumbent: least merit over the category's evaluations at the first proposal,
        // then over those within twice the radius of the incumbent (which keeps the
        // starts of a multi-start apart while sharing nearby information).
        let near_centre = sub.centre.map(|i| cat.to_unit(&self.log[i].0.x));
        let mut centre_idx = None;
        let mut centre_merit = f64::INFINITY;
        for &i in &self.by_category[c] {
            if let Some(uc) = &near_centre {
                let u = cat.to_unit(&self.log[i].0.x);
                let far = u
                    .iter()
                    .zip(uc)
                    .any(|(a, b)| (a - b).abs() > 2.0 * sub.radius);
                if far {
                    continue;
                }
            }
            let m = sub.scalarisation.merit(&self.log[i].1, scaling, penalty);
            if m < centre_merit || (m == centre_merit && Some(i) == sub.centre) {
                centre_merit = m;
                centre_idx = Some(i);
            }
        }
        let Some(centre_idx) = centre_idx.or(sub.centre) else {
            self.subproblems[s].active = false;
            return Vec::new();
        };
        self.subproblems[s].centre = Some(centre_idx);
        if !self.searched.contains(&centre_idx) {
            self.searched.push(centre_idx);
        }
        centre_merit = sub
            .scalarisation
            .merit(&self.log[centre_idx].1, scaling, penalty);
        let centre = cat.to_unit(&self.log[centre_idx].0.x);
        let radius = sub.radius;

        // Neighbours: the usable evaluations nearest the centre.
        let mut near: Vec<(f64, usize)> = self.by_category[c]
            .iter()
            .filter(|i| self.log[**i].1.is_ok())
            .map(|i| {
                let u = cat.to_unit(&self.log[*i].0.x);
                let d2: f64 = u.iter().zip(&centre).map(|(a, b)| (a - b) * (a - b)).sum();
                (d2, *i)
            })
            .collect();
        near.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        near.truncate(4 * (2 * n + 1));
        let local = near
            .iter()
            .filter(|(d2, _)| d2.sqrt() <= 2.0 * radius * (n as f64).sqrt())
            .count();
        let units: Vec<Vec<f64>> = near
            .iter()
            .map(|(_, i)| cat.to_unit(&self.log[*i].0.x))
            .collect();
        let values: Vec<Vec<f64>> = near
            .iter()
            .map(|(_, i)| {
                let e = &self.log[*i].1;
                e.objectives.iter().chain(&e.constraints).copied().collect()
            })
            .collect();
        let pu: Vec<&[f64]> = units.iter().map(Vec::as_slice).collect();
        let pv: Vec<&[f64]> = values.iter().map(Vec::as_slice).collect();

        let mut out = Vec::new();
        if local < n + 1 {
            let u: Vec<f64> = centre
                .iter()
                .map(|ci| (ci + radius * (2.0 * rng.random::<f64>() - 1.0)).clamp(0.0, 1.0))
                .collect();
            if let Some(u) = project_admissible(cat, &u) {
                out.push((
                    Design {
                        category: c,
                        x: cat.from_unit(&u),
                    },
                    false,
                ));
            }
        }
        let models = fit_models(&centre, &pu, &pv, radius);
        let Some(models) = models else {
            return out;
        };
        let (objective_models, constraint_models) = models.split_at(self.n_objectives);
        let (qp, model_merit_at_centre) = sub.scalarisation.step_qp(
            cat,
            TrustRegion {
                centre: &centre,
                radius,
            },
            objective_models,
            constraint_models,
            scaling,
            Penalty {
                weight: penalty,
                backoff: sub.backoff,
            },
        );
        let solution = match qp.solve() {
            Ok(sol) if sol.is_solved() => sol,
            _ => {
                self.shrink(s);
                return out;
            }
        };
        let step: Vec<f64> = solution.x[..n].to_vec();
        let primary = &objective_models[sub.scalarisation.primary];
        let model_merit =
            primary.value / scaling.objectives[sub.scalarisation.primary] + solution.objective;
        let predicted = model_merit_at_centre - model_merit;
        let step_norm = step.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        if predicted
            <= self
                .settings
                .min_decrease
                .max(1e-9 * (1.0 + centre_merit.abs()))
            || step_norm < 1e-3 * self.settings.min_radius
        {
            self.subproblems[s].active = false;
            return out;
        }
        let u: Vec<f64> = centre
            .iter()
            .zip(&step)
            .map(|(a, b)| (a + b).clamp(0.0, 1.0))
            .collect();
        let mut x = cat.from_unit(&u);
        if !cat.admits(&x, 1e-9) {
            match project_admissible(cat, &u) {
                Some(p) => x = cat.from_unit(&p),
                None => {
                    self.shrink(s);
                    return out;
                }
            }
        }
        self.subproblems[s].pending = Some(Pending {
            index: None,
            centre_merit,
            predicted,
            step_norm,
            scaling: scaling.clone(),
        });
        out.push((Design { category: c, x }, true));
        out
    }

    pub(super) fn shrink(&mut self, s: usize) {
        let sub = &mut self.subproblems[s];
        sub.radius *= 0.5;
        if sub.radius < self.settings.min_radius {
            sub.active = false;
        }
    }

    pub(super) fn update_trust_regions(&mut self) {
        let penalty = self.settings.penalty;
        for s in 0..self.subproblems.len() {
            let Some(pending) = self.subproblems[s].pending.take() else {
                continue;
            };
            let Some(index) = pending.index else {
                continue;
            };
            let merit = self.subproblems[s].scalarisation.merit(
                &self.log[index].1,
                &pending.scaling,
                penalty,
            );
            let rho = (pending.centre_merit - merit) / pending.predicted;
            let feasible = self.log[index].1.is_feasible();
            let sub = &mut self.subproblems[s];
            sub.backoff = if feasible {
                (0.5 * sub.backoff).max(CONSTRAINT_BACKOFF)
            } else {
                (10.0 * sub.backoff).min(MAX_CONSTRAINT_BACKOFF)
            };
            if rho > 0.75 && pending.step_norm >= 0.9 * sub.radius {
                sub.radius = (2.0 * sub.radius).min(0.5);
            } else if rho < 0.1 || !rho.is_finite() {
                sub.radius *= 0.5;
                if sub.radius < self.settings.min_radius {
                    sub.active = false;
                }
            }
        }
    }
}
