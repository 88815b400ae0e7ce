//! Time series: one panel per series, stacked, all on the same time axis (s); the
//! time's tick labels and title under the lowest panel only.

use super::axes::{self, AxisSpec, Rect, Scale, TITLE_FONT};
use super::data::Data;
use super::error::PlotError;
use super::svg::{Anchor, INK, PALETTE, Panel, Style, Svg};

/// Margins (px): left (tick labels), right, top (the picture's title).
const LEFT: f64 = 70.0;
const RIGHT: f64 = 22.0;
const TOP: f64 = 34.0;
/// Each panel: its title line, then its plot area, then a gap.
const PANEL_TITLE: f64 = 20.0;
const PANEL_H: f64 = 84.0;
const GAP: f64 = 10.0;
/// Under the lowest panel: time tick labels and title.
const BOTTOM: f64 = 48.0;

/// The time-series picture as a panel `width` px wide: the `series` columns against
/// the column `t` (or the sample number where the data has no `t`).
pub(crate) fn time_series_panel(
    data: &Data,
    series: &[&str],
    width: f64,
) -> Result<Panel, PlotError> {
    let cols: Vec<&[f64]> = series
        .iter()
        .map(|n| {
            data.column(n)
                .ok_or_else(|| PlotError::unknown("series", n, data))
        })
        .collect::<Result<_, _>>()?;
    let index: Vec<f64>;
    let (t, t_title): (&[f64], String) = match data.column("t") {
        Some(t) => (t, data.title("t")),
        None => {
            index = (0..data.len()).map(|k| k as f64).collect();
            (&index, "sample".to_string())
        }
    };
    let (t0, t1) = axes::padded(axes::data_range(t), 0.0);
    let w = width - LEFT - RIGHT;
    let sx = Scale {
        d0: t0,
        d1: t1,
        p0: LEFT,
        p1: LEFT + w,
    };
    let (tt, tstep) = axes::ticks(t0, t1, ((w / 90.0) as usize).max(3));
    let mut svg = Svg::new();
    svg.comment("time series");
    svg.text_styled(LEFT, 22.0, "Time series", Anchor::Start, 15.0, INK, "bold");
    let mut top = TOP;
    for (i, (name, col)) in series.iter().zip(&cols).enumerate() {
        let colour = PALETTE[i % PALETTE.len()];
        let (y0, y1) = axes::padded(axes::data_range(*col), 0.08);
        // A small variation on a large value (an energy's drift) is shown relative
        // to a round offset, so that the tick labels differ.
        let offset = offset_of(y0, y1);
        let (y0, y1) = (y0 - offset, y1 - offset);
        let area = Rect {
            x: LEFT,
            y: top + PANEL_TITLE,
            w,
            h: PANEL_H,
        };
        let sy = Scale {
            d0: y0,
            d1: y1,
            p0: area.y + area.h,
            p1: area.y,
        };
        let (yt, ystep) = axes::ticks(y0, y1, 3);
        let last = i + 1 == series.len();
        let mut title = data.title(name);
        if offset != 0.0 {
            title += &format!(", relative to {}", offset_text(offset, y1 - y0));
        }
        svg.open_group(&format!("series {name}"));
        svg.text_styled(
            LEFT,
            top + PANEL_TITLE - 6.0,
            &title,
            Anchor::Start,
            TITLE_FONT,
            colour,
            "bold",
        );
        axes::frame(
            &mut svg,
            area,
            &AxisSpec {
                scale: sx,
                ticks: &tt,
                step: tstep,
                title: last.then_some(t_title.as_str()),
            },
            &AxisSpec {
                scale: sy,
                ticks: &yt,
                step: ystep,
                title: Some(&title),
            },
        );
        let pts: Vec<(f64, f64)> = t
            .iter()
            .zip(col.iter())
            .map(|(&a, &b)| (sx.map(a), sy.map(b - offset)))
            .collect();
        svg.curve(&pts, Style::stroke(colour, 1.8));
        svg.close_group();
        top += PANEL_TITLE + PANEL_H + GAP;
    }
    Ok(Panel {
        width,
        height: top - GAP + BOTTOM,
        body: svg.finish(),
    })
}

/// The offset a panel's values are shown relative to: 0 unless the span is below
/// 10⁻³ of the magnitude; then the mid value rounded to the power of ten above the
/// span.
fn offset_of(lo: f64, hi: f64) -> f64 {
    let span = hi - lo;
    let mag = lo.abs().max(hi.abs());
    if span.is_nan() || span <= 0.0 || span >= 1e-3 * mag {
        return 0.0;
    }
    let p = 10f64.powf(span.log10().ceil());
    ((lo + hi) / 2.0 / p).round() * p
}

/// The offset as text, with the decimals of the power of ten that rounded it.
fn offset_text(offset: f64, span: f64) -> String {
    let decimals = (-span.log10().ceil()).max(0.0) as usize;
    let s = format!("{offset:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    s.replace('-', "\u{2212}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_drift_on_a_large_value_gets_an_offset() {
        let o = offset_of(-19.620001, -19.619999);
        assert!((o + 19.62).abs() < 1e-12, "{o}");
        assert_eq!(offset_text(o, 2e-6), "\u{2212}19.62");
        assert_eq!(offset_of(-1.0, 1.0), 0.0);
        assert_eq!(offset_of(5.0, 5.1), 0.0);
    }
}
