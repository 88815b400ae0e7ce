//! The path in the plane: (x, y) at equal scale on both axes, the vehicle drawn at
//! intervals along the way, the start, the end and the goal marked.
//!
//! The vehicle is drawn at `snapshots` poses spaced evenly in s + r·|Δθ| (arc length
//! plus the vehicle's size r times the turned angle), so that a turn in place shows
//! as well as a drive. A [`Vehicle::Car`] is drawn to scale (body, and the front
//! wheels at the steering angle φ where the data has it); a [`Vehicle::Arrow`] is a
//! triangle of 6 % of the path's extent.

use super::axes::{self, AxisSpec, Rect, Scale};
use super::data::Data;
use super::error::PlotError;
use super::svg::{Anchor, INK, PALETTE, Panel, Style, Svg};

/// How the vehicle is drawn along a path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Vehicle {
    /// An oriented triangle, sized from the path's extent.
    Arrow,
    /// A car to scale, its reference point the rear-axle midpoint, with wheelbase ℓ
    /// (m): body from −0.3ℓ to 1.3ℓ along the heading and 0.8ℓ wide.
    Car {
        /// Wheelbase ℓ (m).
        wheelbase: f64,
    },
}

/// What the path picture shows: the columns and the vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct PathOptions {
    /// The column along the plane's x axis.
    pub x: String,
    /// The column along the plane's y axis.
    pub y: String,
    /// The heading column (rad); without one no vehicle is drawn.
    pub theta: Option<String>,
    /// The steering angle column (rad) for a car's front wheels.
    pub phi: Option<String>,
    /// The vehicle drawn along the path.
    pub vehicle: Vehicle,
    /// The goal pose [x, y, θ], drawn as a dashed vehicle.
    pub goal: Option<[f64; 3]>,
    /// How many times the vehicle is drawn (default 9: the start, the end and 7
    /// between).
    pub snapshots: usize,
}

impl PathOptions {
    /// Columns `x`, `y`, `theta` (and `phi` when `data` has it), an arrow, no goal.
    pub fn new(data: &Data) -> PathOptions {
        let has = |n: &str| data.index(n).is_some().then(|| n.to_string());
        PathOptions {
            x: "x".into(),
            y: "y".into(),
            theta: has("theta"),
            phi: has("phi"),
            vehicle: Vehicle::Arrow,
            goal: None,
            snapshots: 9,
        }
    }
}

/// Width of the plot area (px).
const AREA_W: f64 = 440.0;
/// Margins: left (tick labels), right, top (title, legend), bottom (labels, title).
const LEFT: f64 = 62.0;
const RIGHT: f64 = 18.0;
const TOP: f64 = 44.0;
const BOTTOM: f64 = 50.0;

/// The path picture as a panel.
pub(crate) fn path_panel(data: &Data, opts: &PathOptions) -> Result<Panel, PlotError> {
    let col = |name: &str| {
        data.column(name)
            .ok_or_else(|| PlotError::unknown("xy", name, data))
    };
    let (xs, ys) = (col(&opts.x)?, col(&opts.y)?);
    let theta = match &opts.theta {
        Some(n) => Some(col(n)?),
        None => None,
    };
    let phi = match &opts.phi {
        Some(n) => Some(col(n)?),
        None => None,
    };
    let mut xr = axes::data_range(xs);
    let mut yr = axes::data_range(ys);
    let include = |r: &mut Option<(f64, f64)>, v: f64| {
        if v.is_finite() {
            *r = Some(r.map_or((v, v), |(lo, hi)| (lo.min(v), hi.max(v))));
        }
    };
    if let Some(g) = opts.goal {
        include(&mut xr, g[0]);
        include(&mut yr, g[1]);
    }
    let extent = match (xr, yr) {
        (Some(a), Some(b)) => (a.1 - a.0).max(b.1 - b.0),
        _ => 0.0,
    };
    let size = match opts.vehicle {
        Vehicle::Car { wheelbase } if wheelbase.is_finite() && wheelbase > 0.0 => wheelbase,
        _ if extent > 0.0 => 0.06 * extent,
        _ => 0.1,
    };
    // Room for the vehicle around the path.
    let reach = match opts.vehicle {
        Vehicle::Car { .. } => 1.35 * size,
        Vehicle::Arrow => 0.7 * size,
    };
    let grow = |r: Option<(f64, f64)>| r.map(|(lo, hi)| (lo - reach, hi + reach));
    let (mut x0, mut x1) = axes::padded(grow(xr), 0.03);
    let (mut y0, mut y1) = axes::padded(grow(yr), 0.03);
    // Equal scale: the area's height follows the data's aspect within limits, and the
    // shorter span is widened to fill the area.
    let area_h = (AREA_W * (y1 - y0) / (x1 - x0)).clamp(280.0, 520.0);
    let s = (AREA_W / (x1 - x0)).min(area_h / (y1 - y0));
    let widen = |lo: &mut f64, hi: &mut f64, page: f64| {
        let mid = (*lo + *hi) / 2.0;
        *lo = mid - page / s / 2.0;
        *hi = mid + page / s / 2.0;
    };
    widen(&mut x0, &mut x1, AREA_W);
    widen(&mut y0, &mut y1, area_h);
    let area = Rect {
        x: LEFT,
        y: TOP,
        w: AREA_W,
        h: area_h,
    };
    let sx = Scale {
        d0: x0,
        d1: x1,
        p0: area.x,
        p1: area.x + area.w,
    };
    let sy = Scale {
        d0: y0,
        d1: y1,
        p0: area.y + area.h,
        p1: area.y,
    };
    let step = axes::nice_step((x1 - x0).max(y1 - y0), 7);
    let xt = axes::ticks_with_step(x0, x1, step);
    let yt = axes::ticks_with_step(y0, y1, step);
    let (xtitle, ytitle) = (data.title(&opts.x), data.title(&opts.y));
    let mut svg = Svg::new();
    svg.comment("path in the plane");
    svg.text_styled(
        LEFT,
        20.0,
        "Path in the plane",
        Anchor::Start,
        15.0,
        INK,
        "bold",
    );
    axes::frame(
        &mut svg,
        area,
        &AxisSpec {
            scale: sx,
            ticks: &xt,
            step,
            title: Some(&xtitle),
        },
        &AxisSpec {
            scale: sy,
            ticks: &yt,
            step,
            title: Some(&ytitle),
        },
    );
    // The y title above the y axis, so that it reads horizontally.
    svg.text(
        LEFT - 7.0,
        TOP - 8.0,
        &ytitle,
        Anchor::End,
        axes::TITLE_FONT,
    );
    let page = |x: f64, y: f64| (sx.map(x), sy.map(y));
    let pts: Vec<(f64, f64)> = xs.iter().zip(ys).map(|(&x, &y)| page(x, y)).collect();

    if let Some(g) = opts.goal {
        svg.open_group("goal");
        let outline = vehicle_outline(opts.vehicle, size, g, 0.0);
        for poly in outline {
            let p: Vec<(f64, f64)> = poly.iter().map(|&(x, y)| page(x, y)).collect();
            svg.polygon(&p, Style::stroke(PALETTE[1], 1.5).dashed("5 3"));
        }
        svg.close_group();
    }
    if let Some(th) = theta {
        svg.open_group("vehicles");
        let body_length = match opts.vehicle {
            Vehicle::Car { .. } => 1.6 * size,
            Vehicle::Arrow => size,
        };
        let picks = snapshots(xs, ys, th, size, body_length, opts.snapshots);
        for (j, &k) in picks.iter().enumerate() {
            let pose = [xs[k], ys[k], th[k]];
            let steer = phi.map_or(0.0, |p| p[k]);
            if !pose.iter().chain([&steer]).all(|v| v.is_finite()) {
                continue;
            }
            let last = j + 1 == picks.len();
            // Solid light fills (no opacity, which not every renderer honours); the
            // path is drawn over the vehicles.
            let (stroke, fill) = if j == 0 {
                (PALETTE[2], "#cfeccf")
            } else if last {
                (PALETTE[0], "#cfe0f1")
            } else {
                ("#666666", "#ececec")
            };
            for (i, poly) in vehicle_outline(opts.vehicle, size, pose, steer)
                .iter()
                .enumerate()
            {
                let p: Vec<(f64, f64)> = poly.iter().map(|&(x, y)| page(x, y)).collect();
                // the body lightly filled, the wheels dark
                let fill = if i == 0 { fill } else { "#444444" };
                svg.polygon(&p, Style::stroke(stroke, 1.0).filled(fill));
            }
        }
        svg.close_group();
    }
    svg.open_group("path");
    svg.curve(&pts, Style::stroke(PALETTE[0], 2.0));
    svg.close_group();
    svg.open_group("markers");
    if let Some(&(px, py)) = pts.iter().find(|(x, y)| x.is_finite() && y.is_finite()) {
        svg.circle(px, py, 4.5, Style::fill(PALETTE[2]));
    }
    if let Some(&(px, py)) = pts
        .iter()
        .rev()
        .find(|(x, y)| x.is_finite() && y.is_finite())
    {
        svg.circle(px, py, 3.5, Style::fill(PALETTE[1]));
    }
    if let Some(g) = opts.goal {
        let (gx, gy) = page(g[0], g[1]);
        svg.circle(gx, gy, 5.0, Style::stroke(PALETTE[1], 2.0));
    }
    svg.close_group();
    legend(&mut svg, opts.goal.is_some());
    Ok(Panel {
        width: LEFT + AREA_W + RIGHT,
        height: TOP + area_h + BOTTOM,
        body: svg.finish(),
    })
}

/// The legend in the top margin, right-aligned: start, end, and the goal where there
/// is one.
fn legend(svg: &mut Svg, goal: bool) {
    svg.open_group("legend");
    let right = LEFT + AREA_W;
    let y = 20.0;
    let mut x = right;
    if goal {
        svg.text(x, y + 4.0, "goal", Anchor::End, axes::TICK_FONT);
        x -= 34.0;
        svg.circle(x, y, 4.5, Style::stroke(PALETTE[1], 2.0));
        x -= 22.0;
    }
    svg.text(x, y + 4.0, "end", Anchor::End, axes::TICK_FONT);
    x -= 28.0;
    svg.circle(x, y, 3.5, Style::fill(PALETTE[1]));
    x -= 20.0;
    svg.text(x, y + 4.0, "start", Anchor::End, axes::TICK_FONT);
    x -= 36.0;
    svg.circle(x, y, 4.5, Style::fill(PALETTE[2]));
    svg.close_group();
}

/// The sample indices at which the vehicle is drawn: targets spaced evenly in
/// s + r·|Δθ| from the first sample to the last (both included), at most `count` of
/// them and at least 0.8 `body` apart (so that the vehicles do not pile up; never
/// fewer than 2), repeats removed.
fn snapshots(xs: &[f64], ys: &[f64], th: &[f64], r: f64, body: f64, count: usize) -> Vec<usize> {
    let n = xs.len().min(ys.len()).min(th.len());
    if n == 0 || count == 0 {
        return Vec::new();
    }
    let mut along = vec![0.0; n];
    for k in 1..n {
        let d = (xs[k] - xs[k - 1]).hypot(ys[k] - ys[k - 1]) + r * (th[k] - th[k - 1]).abs();
        along[k] = along[k - 1] + if d.is_finite() { d } else { 0.0 };
    }
    let total = along[n - 1];
    let count = count.min(((total / (0.8 * body)).floor() as usize + 1).max(2));
    if count == 1 || total == 0.0 {
        return if total == 0.0 {
            vec![0]
        } else {
            vec![0, n - 1]
        };
    }
    let mut picks = Vec::with_capacity(count);
    for j in 0..count {
        let target = total * j as f64 / (count - 1) as f64;
        let k = along.partition_point(|&a| a < target).min(n - 1);
        if picks.last() != Some(&k) {
            picks.push(k);
        }
    }
    picks
}

/// The polygons of the vehicle at `pose` (data coordinates): the body first, then
/// the wheels (a car's front wheels turned by `phi`).
fn vehicle_outline(vehicle: Vehicle, size: f64, pose: [f64; 3], phi: f64) -> Vec<Vec<(f64, f64)>> {
    let (s, c) = pose[2].sin_cos();
    let at = |a: f64, b: f64| (pose[0] + c * a - s * b, pose[1] + s * a + c * b);
    match vehicle {
        Vehicle::Arrow => vec![vec![
            at(0.6 * size, 0.0),
            at(-0.4 * size, 0.35 * size),
            at(-0.2 * size, 0.0),
            at(-0.4 * size, -0.35 * size),
        ]],
        Vehicle::Car { .. } => {
            let l = size;
            let body = vec![
                at(-0.3 * l, -0.4 * l),
                at(1.3 * l, -0.4 * l),
                at(1.3 * l, 0.4 * l),
                at(-0.3 * l, 0.4 * l),
            ];
            let wheel = |cx: f64, cy: f64, angle: f64| {
                let (ws, wc) = angle.sin_cos();
                let (hl, hw) = (0.14 * l, 0.05 * l);
                [(-hl, -hw), (hl, -hw), (hl, hw), (-hl, hw)]
                    .iter()
                    .map(|&(a, b)| at(cx + wc * a - ws * b, cy + ws * a + wc * b))
                    .collect::<Vec<_>>()
            };
            let track = 0.3 * l;
            vec![
                body,
                wheel(0.0, track, 0.0),
                wheel(0.0, -track, 0.0),
                wheel(l, track, phi),
                wheel(l, -track, phi),
            ]
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapshots_include_both_ends_and_turns_in_place() {
        // a turn in place by π/2, then a drive of 1 m
        let q = std::f64::consts::FRAC_PI_2;
        let th = [0.0, 0.5, 1.0, q, q, q];
        let xs = [0.0; 6];
        let ys = [0.0, 0.0, 0.0, 0.0, 0.5, 1.0];
        let p = snapshots(&xs, &ys, &th, 1.0, 0.1, 5);
        assert_eq!(p.first(), Some(&0));
        assert_eq!(p.last(), Some(&5));
        assert!(p.contains(&1) || p.contains(&2), "{p:?}");
    }

    #[test]
    fn the_car_body_is_to_scale() {
        let polys = vehicle_outline(Vehicle::Car { wheelbase: 2.0 }, 2.0, [1.0, 1.0, 0.0], 0.0);
        assert_eq!(polys.len(), 5);
        let xs: Vec<f64> = polys[0].iter().map(|p| p.0).collect();
        assert!((xs[1] - xs[0] - 3.2).abs() < 1e-12); // 1.6 ℓ long
    }
}
