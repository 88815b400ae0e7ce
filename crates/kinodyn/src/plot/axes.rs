//! Axes: data ranges, "nice" tick values (1, 2 or 5 × 10ᵏ apart), tick labels, the
//! linear map from data to the page, and the frame of a 2-D plot.

use super::svg::{Anchor, GRID, INK, Style, Svg};

/// The smallest and largest finite value, or `None` if there is none.
pub(crate) fn data_range<'a>(values: impl IntoIterator<Item = &'a f64>) -> Option<(f64, f64)> {
    let mut r: Option<(f64, f64)> = None;
    for &v in values {
        if v.is_finite() {
            r = Some(match r {
                None => (v, v),
                Some((lo, hi)) => (lo.min(v), hi.max(v)),
            });
        }
    }
    r
}

/// A range worth drawing: an empty range (None) becomes [0, 1], a single value v
/// becomes v ± max(|v|/10, 1), then `pad` (a fraction of the span) is added each side.
pub(crate) fn padded(range: Option<(f64, f64)>, pad: f64) -> (f64, f64) {
    let (lo, hi) = match range {
        None => (0.0, 1.0),
        Some((lo, hi)) if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) => {
            let d = (lo.abs() / 10.0).max(1.0);
            (lo - d, hi + d)
        }
        Some(r) => r,
    };
    let p = (hi - lo) * pad;
    (lo - p, hi + p)
}

/// The tick spacing 1, 2 or 5 × 10ᵏ that puts about `target` ticks on a span.
pub(crate) fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let k = raw.log10().floor();
    let base = 10f64.powf(k);
    let f = raw / base;
    let m = if f < 1.5 {
        1.0
    } else if f < 3.5 {
        2.0
    } else if f < 7.5 {
        5.0
    } else {
        10.0
    };
    m * base
}

/// The multiples of `step` within [lo, hi].
pub(crate) fn ticks_with_step(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// About `target` nice ticks within [lo, hi], and their spacing.
pub(crate) fn ticks(lo: f64, hi: f64, target: usize) -> (Vec<f64>, f64) {
    let step = nice_step(hi - lo, target);
    (ticks_with_step(lo, hi, step), step)
}

/// A tick value as text: as many decimals as the spacing needs, a true minus sign,
/// and exponent notation for very large or small magnitudes.
pub(crate) fn tick_label(v: f64, step: f64) -> String {
    let v = if v.abs() < step * 1e-6 { 0.0 } else { v };
    let big = v.abs() >= 1e5;
    let small = step < 1e-3;
    let s = if big || small {
        let e = format!("{v:e}");
        // keep three significant digits at most
        let (mant, exp) = e.split_once('e').unwrap_or((&e, "0"));
        let mant: f64 = mant.parse().unwrap_or(0.0);
        let m = format!("{:.2}", mant);
        let m = m.trim_end_matches('0').trim_end_matches('.');
        if v == 0.0 {
            "0".to_string()
        } else {
            format!("{m}e{exp}")
        }
    } else {
        let decimals = (-step.log10().floor()).max(0.0) as usize;
        format!("{v:.decimals$}")
    };
    s.replace('-', "\u{2212}")
}

/// The linear map of the data interval [d0, d1] onto the page interval [p0, p1].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Scale {
    /// Data start.
    pub d0: f64,
    /// Data end.
    pub d1: f64,
    /// Page coordinate of d0.
    pub p0: f64,
    /// Page coordinate of d1.
    pub p1: f64,
}

impl Scale {
    /// The page coordinate of the value (NaN stays NaN).
    pub(crate) fn map(&self, v: f64) -> f64 {
        self.p0 + (v - self.d0) / (self.d1 - self.d0) * (self.p1 - self.p0)
    }
}

/// A rectangle on the page: left, top, width, height (px).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rect {
    /// Left edge.
    pub x: f64,
    /// Top edge.
    pub y: f64,
    /// Width.
    pub w: f64,
    /// Height.
    pub h: f64,
}

/// One axis of a 2-D frame: its map, ticks, and title (None: no tick labels nor
/// title, e.g. the shared time axis of all but the lowest panel).
pub(crate) struct AxisSpec<'a> {
    /// Data to page.
    pub scale: Scale,
    /// Tick values.
    pub ticks: &'a [f64],
    /// Tick spacing (for the labels' decimals).
    pub step: f64,
    /// The axis title, with its unit; `None` hides labels and title.
    pub title: Option<&'a str>,
}

/// Tick label size (px).
pub(crate) const TICK_FONT: f64 = 12.0;
/// Axis title size (px).
pub(crate) const TITLE_FONT: f64 = 13.0;

/// Grid, frame, ticks, tick labels and axis titles of a 2-D plot in `area`.
pub(crate) fn frame(svg: &mut Svg, area: Rect, x: &AxisSpec, y: &AxisSpec) {
    svg.open_group("grid");
    for &t in x.ticks {
        let px = x.scale.map(t);
        svg.line(px, area.y, px, area.y + area.h, Style::stroke(GRID, 1.0));
    }
    for &t in y.ticks {
        let py = y.scale.map(t);
        svg.line(area.x, py, area.x + area.w, py, Style::stroke(GRID, 1.0));
    }
    svg.close_group();
    svg.open_group("axes");
    svg.rect(area.x, area.y, area.w, area.h, Style::stroke(INK, 1.0));
    let bottom = area.y + area.h;
    for &t in x.ticks {
        let px = x.scale.map(t);
        svg.line(px, bottom, px, bottom + 4.0, Style::stroke(INK, 1.0));
        if x.title.is_some() {
            svg.text(
                px,
                bottom + 17.0,
                &tick_label(t, x.step),
                Anchor::Middle,
                TICK_FONT,
            );
        }
    }
    for &t in y.ticks {
        let py = y.scale.map(t);
        svg.line(area.x - 4.0, py, area.x, py, Style::stroke(INK, 1.0));
        if y.title.is_some() {
            svg.text(
                area.x - 7.0,
                py + 4.0,
                &tick_label(t, y.step),
                Anchor::End,
                TICK_FONT,
            );
        }
    }
    if let Some(title) = x.title {
        svg.text(
            area.x + area.w / 2.0,
            bottom + 36.0,
            title,
            Anchor::Middle,
            TITLE_FONT,
        );
    }
    svg.close_group();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_steps_are_one_two_five() {
        assert_eq!(nice_step(10.0, 5), 2.0);
        assert_eq!(nice_step(1.0, 5), 0.2);
        assert!((nice_step(7.3, 5) - 1.0).abs() < 1e-15);
        assert_eq!(nice_step(300.0, 6), 50.0);
    }

    #[test]
    fn ticks_lie_inside_and_are_multiples() {
        let (t, step) = ticks(-0.37, 2.81, 5);
        assert_eq!(step, 0.5);
        assert_eq!(t, vec![0.0, 0.5, 1.0, 1.5, 2.0, 2.5]);
    }

    #[test]
    fn labels_use_the_decimals_of_the_step() {
        assert_eq!(tick_label(0.5, 0.5), "0.5");
        assert_eq!(tick_label(-2.0, 1.0), "\u{2212}2");
        assert_eq!(tick_label(1e-17, 0.2), "0.0");
        assert_eq!(tick_label(2e-5, 1e-5), "2e-5".replace('-', "\u{2212}"));
    }

    #[test]
    fn a_single_value_gets_a_range() {
        assert_eq!(padded(Some((3.0, 3.0)), 0.0), (2.0, 4.0));
        assert_eq!(padded(None, 0.0), (0.0, 1.0));
    }
}
