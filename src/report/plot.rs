//! The figure of the mean moving-average reward per condition (the paper's Fig. 5).

use super::summary::{Curves, Summary};
use plotters::prelude::*;

/// Ten colours no two of which are alike (Tableau's ten), for series in every figure.
pub(super) const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// `text`, a number formatted for an axis tick, with the sign of a negative zero dropped: a
/// tick computed as -2e-17 reads `0.0`, not `-0.0`.
pub(super) fn without_negative_zero(text: String) -> String {
    match text.strip_prefix('-') {
        Some(digits) if digits.chars().all(|c| c == '0' || c == '.') => digits.to_owned(),
        _ => text,
    }
}

/// The label of an axis tick at `value`, with `decimals` digits after the point and never
/// `-0`.
pub(super) fn tick_label(value: f64, decimals: usize) -> String {
    without_negative_zero(format!("{value:.decimals$}"))
}

/// An SVG document: one line per condition (mean over robots), a dashed mark at each
/// phase's convergence time.
pub fn reward_figure(summary: &Summary, curves: &Curves) -> String {
    let mut svg = String::new();
    let iterations = curves.curves.iter().map(Vec::len).max().unwrap_or(1).max(2);
    {
        let root = SVGBackend::with_string(&mut svg, (900, 500)).into_drawing_area();
        let drawn = (|| -> Result<(), Box<dyn std::error::Error + '_>> {
            root.fill(&WHITE)?;
            let mut chart = ChartBuilder::on(&root)
                .caption(
                    format!("{}: mean moving-average reward", summary.scenario),
                    ("sans-serif", 22),
                )
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(1f64..iterations as f64, -1.05f64..1.05f64)?;
            chart
                .configure_mesh()
                .x_desc("iteration")
                .x_label_formatter(&|x| tick_label(*x, 0))
                .y_label_formatter(&|y| tick_label(*y, 1))
                .y_desc("reward (moving average)")
                .draw()?;
            for (k, (name, curve)) in curves.names.iter().zip(&curves.curves).enumerate() {
                let colour = PALETTE[k % PALETTE.len()];
                let points = curve
                    .iter()
                    .enumerate()
                    .map(|(i, &(m, _))| ((i + 1) as f64, m));
                chart
                    .draw_series(LineSeries::new(points, colour.stroke_width(2)))?
                    .label(name.as_str())
                    .legend(move |(x, y)| {
                        PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
                let marks = summary
                    .conditions
                    .get(k)
                    .into_iter()
                    .flat_map(|c| &c.convergence);
                for at in marks.filter_map(|p| p.iteration) {
                    chart.draw_series(DashedLineSeries::new(
                        [(at, -1.05), (at, 1.05)],
                        4,
                        4,
                        colour.stroke_width(1),
                    ))?;
                }
            }
            chart
                .configure_series_labels()
                .border_style(BLACK)
                .background_style(WHITE)
                .draw()?;
            root.present()?;
            Ok(())
        })();
        drawn.expect("drawing into a string cannot fail");
    }
    svg
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_labels_never_read_negative_zero() {
        // The reward axis's middle tick, as plotters computes it from -1.05..1.05.
        assert_eq!(tick_label(-1.05 + 5.25 * 0.2, 1), "0.0");
        assert_eq!(tick_label(-0.0, 1), "0.0");
        assert_eq!(tick_label(-0.04, 1), "0.0");
        assert_eq!(tick_label(-0.4, 0), "0");
        assert_eq!(tick_label(-0.2, 1), "-0.2");
        assert_eq!(tick_label(-0.06, 1), "-0.1");
        assert_eq!(tick_label(150.0, 0), "150");
        assert_eq!(tick_label(-10.0, 0), "-10");
        assert_eq!(without_negative_zero("-0.00".to_owned()), "0.00");
        assert_eq!(without_negative_zero("-0.05".to_owned()), "-0.05");
    }

    #[test]
    fn the_reward_figure_has_no_negative_zero_tick() {
        let summary = Summary {
            schema: 1,
            scenario: "s".into(),
            seed: 1,
            reps: 1,
            conditions: Vec::new(),
            tests: Vec::new(),
            untested: None,
            points: Vec::new(),
            forked_from: None,
        };
        let curves = Curves {
            names: vec!["c".into()],
            curves: vec![vec![(-0.5, 0.0), (0.5, 0.0), (0.9, 0.0)]],
        };
        let svg = reward_figure(&summary, &curves);
        let ticks: Vec<&str> = svg
            .split("</text>")
            .filter_map(|t| t.rsplit('>').next())
            .map(str::trim)
            .collect();
        assert!(ticks.contains(&"0.0"), "{ticks:?}");
        assert!(ticks.contains(&"-0.2"), "{ticks:?}");
        assert!(!ticks.contains(&"-0.0"), "{ticks:?}");
    }
}
