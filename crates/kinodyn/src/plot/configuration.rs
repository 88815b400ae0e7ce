//! The motion in configuration space: the curve (x(t), y(t), θ(t)) in 3-D, seen in an
//! axonometric projection (azimuth −55°, elevation 28°), inside a box whose floor and
//! two back walls carry the grid, with the curve's shadow on the floor (θ at the
//! bottom of its axis) and drop lines from the curve to the shadow.
//!
//! Each axis has its own scale (x, y in m and θ in rad are not comparable); the box
//! is 1 × 1 × 0.85 in those scaled units.

use super::axes::{self, TICK_FONT, TITLE_FONT};
use super::data::Data;
use super::error::PlotError;
use super::svg::{Anchor, GRID, INK, PALETTE, Panel, Style, Svg};

/// Azimuth of the viewer (rad), measured from the x axis.
const AZIMUTH: f64 = -55.0 * std::f64::consts::PI / 180.0;
/// Elevation of the viewer above the floor (rad).
const ELEVATION: f64 = 28.0 * std::f64::consts::PI / 180.0;
/// Height of the box relative to its sides.
const BOX_H: f64 = 0.85;
/// Panel size (px) and margins.
const WIDTH: f64 = 500.0;
const HEIGHT: f64 = 470.0;
const MARGIN_X: f64 = 76.0;
const TOP: f64 = 52.0;
const BOTTOM: f64 = 66.0;
/// Number of drop lines from the curve to its shadow.
const DROPS: usize = 12;

/// A point of the unit box, (u, v, w) ∈ [0, 1]³ → (right, up, depth toward the
/// viewer) before scaling.
fn project(u: f64, v: f64, w: f64) -> (f64, f64) {
    let (p0, p1, p2) = (u - 0.5, v - 0.5, (w - 0.5) * BOX_H);
    let (sa, ca) = AZIMUTH.sin_cos();
    let (se, ce) = ELEVATION.sin_cos();
    // right R = (−sin a, cos a, 0), up U = (−sin e cos a, −sin e sin a, cos e)
    let right = -sa * p0 + ca * p1;
    let up = -se * ca * p0 - se * sa * p1 + ce * p2;
    (right, up)
}

/// The configuration-space picture as a panel: `axes` names the x, y and θ columns.
pub(crate) fn configuration_panel(data: &Data, axes_names: [&str; 3]) -> Result<Panel, PlotError> {
    let cols: Vec<&[f64]> = axes_names
        .iter()
        .map(|n| {
            data.column(n)
                .ok_or_else(|| PlotError::unknown("config", n, data))
        })
        .collect::<Result<_, _>>()?;
    let ranges: Vec<(f64, f64)> = cols
        .iter()
        .map(|c| axes::padded(axes::data_range(*c), 0.04))
        .collect();
    let tick_sets: Vec<(Vec<f64>, f64)> = ranges.iter().map(|r| axes::ticks(r.0, r.1, 4)).collect();
    let norm = |i: usize, v: f64| (v - ranges[i].0) / (ranges[i].1 - ranges[i].0);

    // Fit the box's corners into the panel.
    let corners: Vec<(f64, f64)> = (0..8)
        .map(|k| project((k & 1) as f64, ((k >> 1) & 1) as f64, ((k >> 2) & 1) as f64))
        .collect();
    let (lo_r, hi_r) = axes::data_range(corners.iter().map(|c| &c.0)).expect("corners");
    let (lo_u, hi_u) = axes::data_range(corners.iter().map(|c| &c.1)).expect("corners");
    let scale =
        ((WIDTH - 2.0 * MARGIN_X) / (hi_r - lo_r)).min((HEIGHT - TOP - BOTTOM) / (hi_u - lo_u));
    let cx = WIDTH / 2.0 - scale * (lo_r + hi_r) / 2.0;
    let cy = TOP + (HEIGHT - TOP - BOTTOM) / 2.0 + scale * (lo_u + hi_u) / 2.0;
    let page = |u: f64, v: f64, w: f64| {
        let (r, up) = project(u, v, w);
        (cx + scale * r, cy - scale * up)
    };

    let mut svg = Svg::new();
    svg.comment("configuration space");
    svg.text_styled(
        MARGIN_X - 40.0,
        22.0,
        &format!(
            "Configuration space ({}, {}, {})",
            super::labels::display_name(axes_names[0]),
            super::labels::display_name(axes_names[1]),
            super::labels::display_name(axes_names[2])
        ),
        Anchor::Start,
        15.0,
        INK,
        "bold",
    );

    // Floor w = 0, back walls u = 0 and v = 1 (the viewer is at +x, −y, above).
    svg.open_group("box");
    let floor = [
        page(0., 0., 0.),
        page(1., 0., 0.),
        page(1., 1., 0.),
        page(0., 1., 0.),
    ];
    let wall_u = [
        page(0., 0., 0.),
        page(0., 1., 0.),
        page(0., 1., 1.),
        page(0., 0., 1.),
    ];
    let wall_v = [
        page(0., 1., 0.),
        page(1., 1., 0.),
        page(1., 1., 1.),
        page(0., 1., 1.),
    ];
    svg.polygon(&floor, Style::fill("#f4f4f4"));
    svg.polygon(&wall_u, Style::fill("#f9f9f9"));
    svg.polygon(&wall_v, Style::fill("#f9f9f9"));
    let grid = Style::stroke(GRID, 1.0);
    let seg =
        |svg: &mut Svg, a: (f64, f64), b: (f64, f64), s: Style| svg.line(a.0, a.1, b.0, b.1, s);
    for &t in &tick_sets[0].0 {
        let u = norm(0, t);
        seg(&mut svg, page(u, 0., 0.), page(u, 1., 0.), grid);
        seg(&mut svg, page(u, 1., 0.), page(u, 1., 1.), grid);
    }
    for &t in &tick_sets[1].0 {
        let v = norm(1, t);
        seg(&mut svg, page(0., v, 0.), page(1., v, 0.), grid);
        seg(&mut svg, page(0., v, 0.), page(0., v, 1.), grid);
    }
    for &t in &tick_sets[2].0 {
        let w = norm(2, t);
        seg(&mut svg, page(0., 0., w), page(0., 1., w), grid);
        seg(&mut svg, page(0., 1., w), page(1., 1., w), grid);
    }
    let edge = Style::stroke("#999999", 1.0);
    for poly in [&floor, &wall_u, &wall_v] {
        for i in 0..4 {
            seg(&mut svg, poly[i], poly[(i + 1) % 4], edge);
        }
    }
    svg.close_group();

    let n = data.len();
    let curve: Vec<(f64, f64, f64)> = (0..n)
        .map(|k| {
            (
                norm(0, cols[0][k]),
                norm(1, cols[1][k]),
                norm(2, cols[2][k]),
            )
        })
        .collect();
    svg.open_group("shadow");
    let shadow: Vec<(f64, f64)> = curve.iter().map(|&(u, v, _)| page(u, v, 0.0)).collect();
    svg.curve(&shadow, Style::stroke("#b0b0b0", 1.6));
    svg.close_group();
    svg.open_group("drops");
    if n > 1 {
        for j in 0..=DROPS {
            let k = j * (n - 1) / DROPS;
            let (u, v, w) = curve[k];
            if u.is_finite() && v.is_finite() && w.is_finite() {
                seg(
                    &mut svg,
                    page(u, v, 0.0),
                    page(u, v, w),
                    Style::stroke("#c8c8c8", 1.0).dashed("3 3"),
                );
            }
        }
    }
    svg.close_group();
    svg.open_group("curve");
    let line: Vec<(f64, f64)> = curve.iter().map(|&(u, v, w)| page(u, v, w)).collect();
    svg.curve(&line, Style::stroke(PALETTE[0], 2.2));
    let finite: Vec<&(f64, f64)> = line
        .iter()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    if let (Some(a), Some(b)) = (finite.first(), finite.last()) {
        svg.circle(a.0, a.1, 4.5, Style::fill(PALETTE[2]));
        svg.circle(b.0, b.1, 4.5, Style::fill(PALETTE[1]));
    }
    svg.close_group();

    // Ticks and titles on the front edges: x along v = 0, y along u = 1 (both on the
    // floor), θ up the left vertical edge u = v = 0.
    svg.open_group("axes");
    let centre = page(0.5, 0.5, 0.0);
    let outward = |p: (f64, f64)| {
        let (dx, dy) = (p.0 - centre.0, p.1 - centre.1);
        let l = dx.hypot(dy).max(1e-9);
        (dx / l, dy / l)
    };
    let anchor = |o: (f64, f64)| {
        if o.0 > 0.35 {
            Anchor::Start
        } else if o.0 < -0.35 {
            Anchor::End
        } else {
            Anchor::Middle
        }
    };
    let floor_axis = |svg: &mut Svg, i: usize, at: &dyn Fn(f64) -> (f64, f64, f64)| {
        let (ticks, step) = &tick_sets[i];
        let mid = at(0.5);
        let o = outward(page(mid.0, mid.1, mid.2));
        for &t in ticks {
            let (u, v, w) = at(norm(i, t));
            let p = page(u, v, w);
            svg.line(
                p.0,
                p.1,
                p.0 + 5.0 * o.0,
                p.1 + 5.0 * o.1,
                Style::stroke(INK, 1.0),
            );
            svg.text(
                p.0 + 12.0 * o.0,
                p.1 + 12.0 * o.1 + 4.0,
                &axes::tick_label(t, *step),
                anchor(o),
                TICK_FONT,
            );
        }
        let p = page(mid.0, mid.1, mid.2);
        svg.text(
            p.0 + 44.0 * o.0,
            p.1 + 44.0 * o.1 + 5.0,
            &data.title(axes_names[i]),
            anchor(o),
            TITLE_FONT,
        );
    };
    floor_axis(&mut svg, 0, &|s| (s, 0.0, 0.0));
    floor_axis(&mut svg, 1, &|s| (1.0, s, 0.0));
    let (ticks, step) = &tick_sets[2];
    for &t in ticks {
        let p = page(0.0, 0.0, norm(2, t));
        svg.line(p.0 - 5.0, p.1, p.0, p.1, Style::stroke(INK, 1.0));
        svg.text(
            p.0 - 8.0,
            p.1 + 4.0,
            &axes::tick_label(t, *step),
            Anchor::End,
            TICK_FONT,
        );
    }
    let top = page(0.0, 0.0, 1.0);
    svg.text(
        top.0,
        top.1 - 12.0,
        &data.title(axes_names[2]),
        Anchor::Middle,
        TITLE_FONT,
    );
    svg.close_group();
    Ok(Panel {
        width: WIDTH,
        height: HEIGHT,
        body: svg.finish(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_back_corner_is_highest_on_the_floor() {
        // The viewer looks from +x, −y: (0, 1, 0) is the floor's far corner, drawn
        // highest; (1, 0, 0) the near one, drawn lowest.
        let far = project(0.0, 1.0, 0.0).1;
        let near = project(1.0, 0.0, 0.0).1;
        let side = project(0.0, 0.0, 0.0).1;
        assert!(far > side && side > near);
        // vertical lines stay vertical
        assert!((project(0.3, 0.2, 0.0).0 - project(0.3, 0.2, 1.0).0).abs() < 1e-15);
    }
}
