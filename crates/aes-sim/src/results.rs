//! Results of a run: a columnar time series and a summary.

use std::borrow::Cow;
use std::collections::BTreeMap;

use serde::Serialize;

/// Named columns of equal length, one row per controller cycle. Channel
/// names carry their unit (`ego.vx_mps`); a value that does not exist at a
/// row (a target not seen, a status channel a controller did not report) is
/// NaN. Columns keep the order in which they first appeared.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct TimeSeries {
    names: Vec<String>,
    columns: Vec<Vec<f64>>,
    #[serde(skip)]
    index: BTreeMap<String, usize>,
    rows: usize,
}

impl TimeSeries {
    /// An empty series.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of rows.
    #[must_use]
    pub fn len(&self) -> usize {
        self.rows
    }

    /// Whether there is no row.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.rows == 0
    }

    /// Channel names in order of appearance.
    #[must_use]
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The column of `name`, if it exists.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&[f64]> {
        let i = *self.index.get(name)?;
        self.columns.get(i).map(Vec::as_slice)
    }

    /// Iterator over (name, column).
    pub fn iter(&self) -> impl Iterator<Item = (&str, &[f64])> {
        self.names
            .iter()
            .zip(&self.columns)
            .map(|(n, c)| (n.as_str(), c.as_slice()))
    }

    /// Appends one row. Channels new in this row are back-filled with NaN;
    /// known channels missing from the row get NaN.
    pub fn push_row(&mut self, row: &[(String, f64)]) {
        // The usual row: the known channels in their order (one string
        // comparison per channel instead of two map lookups).
        if row.len() == self.names.len() && row.iter().zip(&self.names).all(|((n, _), m)| n == m) {
            for ((_, value), column) in row.iter().zip(&mut self.columns) {
                column.push(*value);
            }
            self.rows = self.rows.saturating_add(1);
            return;
        }
        for (name, _) in row {
            if !self.index.contains_key(name) {
                self.index.insert(name.clone(), self.names.len());
                self.names.push(name.clone());
                self.columns.push(vec![f64::NAN; self.rows]);
            }
        }
        for column in &mut self.columns {
            column.push(f64::NAN);
        }
        for (name, value) in row {
            if let Some(slot) = self
                .index
                .get(name)
                .and_then(|&i| self.columns.get_mut(i))
                .and_then(|c| c.last_mut())
            {
                *slot = *value;
            }
        }
        self.rows = self.rows.saturating_add(1);
    }

    /// Appends one row given by position: `fixed` under `fixed_names`, then
    /// `status` under `status_prefix` + its names. The usual row (the same
    /// channels as the known columns, in their order) is written without
    /// allocating; otherwise as [`Self::push_row`] (new channels are added,
    /// missing ones get NaN). Values beyond `fixed_names` are ignored.
    pub fn push_record(
        &mut self,
        fixed_names: &[String],
        fixed: &[f64],
        status_prefix: &str,
        status: &[(Cow<'static, str>, f64)],
    ) {
        let n = fixed_names.len().min(fixed.len());
        let same = self.names.len() == n.saturating_add(status.len())
            && self
                .names
                .iter()
                .zip(fixed_names.iter().take(n))
                .all(|(a, b)| a == b)
            && self
                .names
                .iter()
                .skip(n)
                .zip(status)
                .all(|(a, (b, _))| a.strip_prefix(status_prefix) == Some(b.as_ref()));
        if same {
            let values = fixed
                .iter()
                .take(n)
                .copied()
                .chain(status.iter().map(|(_, v)| *v));
            for (column, value) in self.columns.iter_mut().zip(values) {
                column.push(value);
            }
            self.rows = self.rows.saturating_add(1);
            return;
        }
        let row: Vec<(String, f64)> = fixed_names
            .iter()
            .zip(fixed)
            .map(|(name, v)| (name.clone(), *v))
            .chain(
                status
                    .iter()
                    .map(|(name, v)| (format!("{status_prefix}{name}"), *v)),
            )
            .collect();
        self.push_row(&row);
    }

    /// Linear interpolation of `name` at time `t_s` (on the `time_s`
    /// column); `None` outside the recorded span or for an unknown channel.
    #[must_use]
    pub fn value_at(&self, name: &str, t_s: f64) -> Option<f64> {
        let t = self.get("time_s")?;
        let y = self.get(name)?;
        let first = *t.first()?;
        let last = *t.last()?;
        if !(t_s >= first && t_s <= last) {
            return None;
        }
        let k = t.partition_point(|&ti| ti < t_s);
        if k == 0 {
            return y.first().copied();
        }
        let (t0, t1) = (*t.get(k.saturating_sub(1))?, *t.get(k)?);
        let (y0, y1) = (*y.get(k.saturating_sub(1))?, *y.get(k)?);
        if t1 <= t0 {
            return Some(y1);
        }
        Some(y0 + (y1 - y0) * (t_s - t0) / (t1 - t0))
    }
}

/// The first contact of the ego body with a target or obstacle.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Collision {
    /// Time of the contact, s.
    pub time_s: f64,
    /// Label of what was hit.
    pub with: String,
    /// Ego speed over ground at contact, m/s.
    pub ego_speed_mps: f64,
    /// Magnitude of the ego's velocity relative to the object, m/s.
    pub relative_speed_mps: f64,
}

/// Key figures of a run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// Scenario name.
    pub scenario: String,
    /// Controller name.
    pub controller: String,
    /// Simulated time, s.
    pub simulated_s: f64,
    /// Whether the ego body touched a target or an obstacle (exact box
    /// test at every plant step).
    pub collision: bool,
    /// The first contact.
    pub first_collision: Option<Collision>,
    /// Ego speed at the first contact (`None` without collision), m/s.
    pub impact_speed_mps: Option<f64>,
    /// Smallest distance between the ego body and any target, m (∞ without
    /// targets, 0 on contact).
    pub min_target_distance_m: f64,
    /// Smallest distance to each target, by label, m.
    pub min_distance_by_target_m: Vec<(String, f64)>,
    /// Smallest distance between the ego body and any static obstacle, m.
    pub min_obstacle_distance_m: f64,
    /// Largest |lateral acceleration|, m/s².
    pub max_lateral_accel_mps2: f64,
    /// Largest deceleration (−a_x), m/s².
    pub max_deceleration_mps2: f64,
    /// Largest |yaw rate|, rad/s.
    pub max_yaw_rate_radps: f64,
    /// Largest |actual road-wheel angle|, rad.
    pub max_road_wheel_angle_rad: f64,
    /// Largest distance by which a body corner left the road, m (0 = never).
    pub max_road_departure_m: f64,
    /// First controller cycle at which the controller reported
    /// `intervening`, s.
    pub activation_time_s: Option<f64>,
    /// Lateral offset d gained in the 1 s after activation, m.
    pub lateral_offset_1s_after_activation_m: Option<f64>,
    /// Final speed, m/s.
    pub final_speed_mps: f64,
    /// Final arc length of the CoG, m.
    pub final_s_m: f64,
    /// Final lateral offset of the CoG, m.
    pub final_lateral_offset_m: f64,
}

impl Summary {
    /// Lateral offset gained `after_s` seconds after `t0_s`, from the
    /// `ego.d_m` channel: d(t0 + after) − d(t0).
    #[must_use]
    pub fn lateral_offset_after(series: &TimeSeries, t0_s: f64, after_s: f64) -> Option<f64> {
        let d0 = series.value_at("ego.d_m", t0_s)?;
        let d1 = series.value_at("ego.d_m", t0_s + after_s)?;
        Some(d1 - d0)
    }
}

/// A finished run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimResult {
    /// Every logged channel.
    pub series: TimeSeries,
    /// Key figures.
    pub summary: Summary,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_backfill_and_interpolate() {
        let mut ts = TimeSeries::new();
        ts.push_row(&[("time_s".into(), 0.0), ("a".into(), 1.0)]);
        ts.push_row(&[("time_s".into(), 1.0), ("b".into(), 5.0)]);
        assert_eq!(ts.len(), 2);
        assert!(ts.get("b").unwrap()[0].is_nan());
        assert!(ts.get("a").unwrap()[1].is_nan());
        ts.push_row(&[("time_s".into(), 2.0), ("b".into(), 7.0)]);
        assert!((ts.value_at("b", 1.5).unwrap() - 6.0).abs() < 1e-12);
        assert!(ts.value_at("b", 2.5).is_none());
        assert_eq!(ts.names(), &["time_s".to_string(), "a".into(), "b".into()]);
    }
}
