//! `replay.html`: the tapes and their scene as JSON in the page, played by a small renderer
//! of its own (`player/`, canvas 2D: solids as shaded polygons, back to front), with a
//! timeline to scrub and play. Nothing is fetched.

use super::{Scene, Tape};
use crate::report::{Provenance, escape};
use crate::scenario::Setup;
use serde::Serialize;
use std::fmt::Write as _;

/// The page's script, its four parts in one function whose scope they share: the data and
/// forward kinematics, the recording played back, the renderer, and the controls.
const PLAYER: [&str; 4] = [
    include_str!("player/kinematics.js"),
    include_str!("player/playback.js"),
    include_str!("player/render.js"),
    include_str!("player/controls.js"),
];

/// The page's style.
const STYLE: &str = include_str!("player/style.css");

/// What the page reads.
#[derive(Serialize)]
struct Data<'a> {
    scene: Scene,
    /// One recording per condition.
    runs: Vec<Run<'a>>,
    provenance: Option<&'a Provenance>,
}

#[derive(Serialize)]
struct Run<'a> {
    condition: &'a str,
    rep: u32,
    tape: &'a Tape,
}

/// The page replaying `tapes` (one per condition of `setup`, any order) with `provenance`.
pub fn page(setup: &Setup, tapes: &[Tape], provenance: Option<&Provenance>) -> String {
    let runs = tapes
        .iter()
        .map(|tape| Run {
            condition: setup
                .conditions
                .get(tape.condition)
                .map_or("", |c| c.name.as_str()),
            rep: tape.robot.rep,
            tape,
        })
        .collect();
    let data = Data {
        // Every tape is of the same robot, in one condition each.
        scene: Scene::of(setup, tapes.first().map_or(0, |t| t.robot.index)),
        runs,
        provenance,
    };
    // In a script element, "</" would end it early: JSON may write "<" as an escape.
    let json = serde_json::to_string(&data)
        .expect("a replay always serializes")
        .replace('<', "\\u003c");
    let rep = tapes.first().map_or(0, |t| t.robot.rep);
    let title = format!("motorlex replay: {}, repetition {rep}", setup.name);
    let player = format!("(function () {{\n'use strict';\n{}}})();", PLAYER.concat());
    let mut out = String::with_capacity(json.len() + player.len() + 4096);
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{title}</title>\
         <script>window.onerror=function(){{var r=document.documentElement;\
         r.setAttribute('data-errors',(+r.getAttribute('data-errors')||0)+1);}};</script>\
         <style>{STYLE}</style></head><body>\n\
         <header><h1>{title}</h1><p id=\"about\"></p></header>\n\
         <main><div id=\"stage\"><canvas id=\"view\" width=\"800\" height=\"560\" \
         aria-label=\"the robot, its table and its caregiver in 3D\"></canvas>\
         <p class=\"hint\">Drag to turn the view, scroll to zoom; space plays and pauses, \
         the arrow keys step.</p></div>\n\
         <aside id=\"panel\"></aside></main>\n\
         <section id=\"controls\"><button id=\"play\" type=\"button\">Play</button>\
         <label>speed <select id=\"speed\"><option value=\"0.5\">0.5x</option>\
         <option value=\"1\" selected>1x</option><option value=\"2\">2x</option>\
         <option value=\"4\">4x</option><option value=\"16\">16x</option></select></label>\
         <label id=\"pick\">condition <select id=\"condition\"></select></label>\
         <input id=\"scrub\" type=\"range\" min=\"0\" max=\"0\" value=\"0\" aria-label=\"step\">\
         <canvas id=\"strip\" width=\"1100\" height=\"64\" aria-label=\"timeline\"></canvas>\
         <p class=\"hint\" id=\"key\"></p></section>\n\
         <script type=\"application/json\" id=\"replay-data\">{json}</script>\n\
         <script>{player}</script>\n</body></html>\n",
        title = escape(&title),
    );
    out
}
