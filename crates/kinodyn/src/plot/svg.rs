//! A small SVG writer: the elements the pictures use, numbers in a fixed format, so
//! that the same picture is always the same bytes.

use std::fmt::Write;

/// The palette of curves (the "tab10" colours of matplotlib, in its order).
pub(crate) const PALETTE: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];
/// Axis lines, tick labels and axis titles.
pub(crate) const INK: &str = "#222222";
/// Grid lines.
pub(crate) const GRID: &str = "#e4e4e4";
/// The font of every text.
const FONT: &str = "DejaVu Sans, Verdana, Arial, sans-serif";

/// A number in user units as the SVG text writes it: rounded to 0.01, trailing
/// zeros dropped, never `-0`.
pub(crate) fn num(v: f64) -> String {
    let r = (v * 100.0).round() / 100.0;
    let r = if r == 0.0 { 0.0 } else { r };
    let s = format!("{r:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// Text with the XML specials escaped.
pub(crate) fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// How a text is placed relative to its anchor point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Anchor {
    /// The point is the text's left end.
    Start,
    /// The point is the text's centre.
    Middle,
    /// The point is the text's right end.
    End,
}

impl Anchor {
    fn as_str(self) -> &'static str {
        match self {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        }
    }
}

/// The stroke and fill of a shape.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Style<'a> {
    /// Stroke colour, or `none`.
    pub stroke: &'a str,
    /// Stroke width (px).
    pub width: f64,
    /// Fill colour, or `none`.
    pub fill: &'a str,
    /// A dash pattern (`"4 3"`), or none.
    pub dash: Option<&'a str>,
}

impl<'a> Style<'a> {
    /// A line of the colour and width, no fill.
    pub(crate) fn stroke(stroke: &'a str, width: f64) -> Self {
        Style {
            stroke,
            width,
            fill: "none",
            dash: None,
        }
    }

    /// A filled shape without outline.
    pub(crate) fn fill(fill: &'a str) -> Self {
        Style {
            stroke: "none",
            width: 0.0,
            fill,
            dash: None,
        }
    }

    /// This style dashed.
    pub(crate) fn dashed(mut self, dash: &'a str) -> Self {
        self.dash = Some(dash);
        self
    }

    /// This style filled with `fill`.
    pub(crate) fn filled(mut self, fill: &'a str) -> Self {
        self.fill = fill;
        self
    }

    fn attrs(&self) -> String {
        let mut s = format!(r#" fill="{}""#, self.fill);
        if self.stroke != "none" {
            let _ = write!(
                s,
                r#" stroke="{}" stroke-width="{}" stroke-linejoin="round" stroke-linecap="round""#,
                self.stroke,
                num(self.width)
            );
        }
        if let Some(d) = self.dash {
            let _ = write!(s, r#" stroke-dasharray="{d}""#);
        }
        s
    }
}

/// The body of a picture being written: elements appended in drawing order.
#[derive(Debug, Default, Clone)]
pub(crate) struct Svg {
    out: String,
}

impl Svg {
    /// An empty body.
    pub(crate) fn new() -> Self {
        Svg::default()
    }

    /// The elements written.
    pub(crate) fn finish(self) -> String {
        self.out
    }

    /// A comment naming what follows (kept in the output for readers of the file).
    pub(crate) fn comment(&mut self, what: &str) {
        let _ = writeln!(self.out, "<!-- {} -->", escape(what).replace("--", "- -"));
    }

    /// Opens a group `<g>` with an optional `class` naming its role.
    pub(crate) fn open_group(&mut self, class: &str) {
        let _ = writeln!(self.out, r#"<g class="{}">"#, escape(class));
    }

    /// Opens a translated group.
    pub(crate) fn open_translated(&mut self, class: &str, dx: f64, dy: f64) {
        let _ = writeln!(
            self.out,
            r#"<g class="{}" transform="translate({} {})">"#,
            escape(class),
            num(dx),
            num(dy)
        );
    }

    /// Closes a group.
    pub(crate) fn close_group(&mut self) {
        self.out.push_str("</g>\n");
    }

    /// Raw SVG text (an already written body).
    pub(crate) fn raw(&mut self, body: &str) {
        self.out.push_str(body);
    }

    /// A line segment from (x1, y1) to (x2, y2).
    pub(crate) fn line(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, style: Style) {
        let _ = writeln!(
            self.out,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}"{}/>"#,
            num(x1),
            num(y1),
            num(x2),
            num(y2),
            style.attrs()
        );
    }

    /// A rectangle with corner (x, y), width w, height h.
    pub(crate) fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, style: Style) {
        let _ = writeln!(
            self.out,
            r#"<rect x="{}" y="{}" width="{}" height="{}"{}/>"#,
            num(x),
            num(y),
            num(w),
            num(h),
            style.attrs()
        );
    }

    /// A circle of centre (cx, cy) and radius r.
    pub(crate) fn circle(&mut self, cx: f64, cy: f64, r: f64, style: Style) {
        let _ = writeln!(
            self.out,
            r#"<circle cx="{}" cy="{}" r="{}"{}/>"#,
            num(cx),
            num(cy),
            num(r),
            style.attrs()
        );
    }

    /// A closed polygon through the points.
    pub(crate) fn polygon(&mut self, points: &[(f64, f64)], style: Style) {
        let _ = writeln!(
            self.out,
            r#"<polygon points="{}"{}/>"#,
            point_list(points),
            style.attrs()
        );
    }

    /// An open curve through the points, split where a point is not finite, with the
    /// points closer than 0.3 px to the last one kept left out.
    pub(crate) fn curve(&mut self, points: &[(f64, f64)], style: Style) {
        for run in points.split(|(x, y)| !(x.is_finite() && y.is_finite())) {
            let kept = thin(run, 0.3);
            match kept.len() {
                0 => {}
                1 => self.circle(kept[0].0, kept[0].1, style.width, Style::fill(style.stroke)),
                _ => {
                    let _ = writeln!(
                        self.out,
                        r#"<polyline points="{}"{}/>"#,
                        point_list(&kept),
                        style.attrs()
                    );
                }
            }
        }
    }

    /// A text at (x, y) (the baseline), `size` px.
    pub(crate) fn text(&mut self, x: f64, y: f64, s: &str, anchor: Anchor, size: f64) {
        self.text_styled(x, y, s, anchor, size, INK, "normal");
    }

    /// A text with a colour and weight (`normal`, `bold`).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn text_styled(
        &mut self,
        x: f64,
        y: f64,
        s: &str,
        anchor: Anchor,
        size: f64,
        colour: &str,
        weight: &str,
    ) {
        let weight = if weight == "normal" {
            String::new()
        } else {
            format!(r#" font-weight="{weight}""#)
        };
        let _ = writeln!(
            self.out,
            r#"<text x="{}" y="{}" font-family="{FONT}" font-size="{}" text-anchor="{}" fill="{colour}"{weight}>{}</text>"#,
            num(x),
            num(y),
            num(size),
            anchor.as_str(),
            escape(s)
        );
    }
}

/// `x1,y1 x2,y2 …`.
fn point_list(points: &[(f64, f64)]) -> String {
    let mut s = String::new();
    for (i, (x, y)) in points.iter().enumerate() {
        if i > 0 {
            s.push(' ');
        }
        let _ = write!(s, "{},{}", num(*x), num(*y));
    }
    s
}

/// The points with those closer than `eps` to the last kept one left out (the last
/// point always kept).
fn thin(points: &[(f64, f64)], eps: f64) -> Vec<(f64, f64)> {
    let mut kept: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for (i, &p) in points.iter().enumerate() {
        let last = i + 1 == points.len();
        match kept.last() {
            Some(&q) if !last && (p.0 - q.0).hypot(p.1 - q.1) < eps => {}
            Some(&q) if last && kept.len() > 1 && (p.0 - q.0).hypot(p.1 - q.1) < eps => {
                *kept.last_mut().expect("non-empty") = p;
            }
            _ => kept.push(p),
        }
    }
    kept
}

/// A drawn picture: its size (px) and its elements, origin at its top left.
#[derive(Debug, Clone)]
pub(crate) struct Panel {
    /// Width (px).
    pub width: f64,
    /// Height (px).
    pub height: f64,
    /// The elements.
    pub body: String,
}

impl Panel {
    /// The panel alone as an SVG document.
    pub(crate) fn document(&self) -> String {
        document(self.width, self.height, &self.body)
    }
}

/// An SVG document of the size with a white background and the body.
pub(crate) fn document(width: f64, height: f64, body: &str) -> String {
    let (w, h) = (num(width), num(height));
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n\
         <rect x=\"0\" y=\"0\" width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n{body}</svg>\n"
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_rounded_and_trimmed() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(1.256), "1.26");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(-2.5), "-2.5");
    }

    #[test]
    fn thinning_keeps_the_ends() {
        let p: Vec<(f64, f64)> = (0..=100).map(|i| (i as f64 * 0.01, 0.0)).collect();
        let k = thin(&p, 0.3);
        assert_eq!(k.first(), Some(&(0.0, 0.0)));
        assert_eq!(k.last(), Some(&(1.0, 0.0)));
        assert!(k.len() <= 5, "{k:?}");
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(escape("a<b & \"c\""), "a&lt;b &amp; &quot;c&quot;");
    }
}
