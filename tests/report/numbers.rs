//! What every picture shares, seen in the documents they write: names escaped; coordinates
//! rounded to the nearest tenth of a pixel and written short (`12`, `3.5`, never `3.0` or
//! `-0`); the scale bar a round length (the smallest of 1, 2 or 5 times a power of ten that is
//! at least 110 pixels long) labelled in short text; one colour per UAV, the same in every
//! picture (Tableau 10, then distinct hues); the assembly levels on a ramp from dark to
//! light, each node's text black or white by the luminance under it; every face shaded from
//! its part's colour, its edges darker. Each rule is checked against a reference written here
//! from its definition.

use super::{arcas11, report_file};
use crate::support::svg::{Element, elements, number_tokens, world};
use aerie::report::structure::{self, StructureOptions};
use aerie::report::{Colouring, ReportOptions, Solids, graph, site};
use aerie::scene::{self, Scene};

/// Attributes whose numbers are coordinates or sizes in pixels.
const COORDINATES: [&str; 16] = [
    "x",
    "y",
    "x1",
    "y1",
    "x2",
    "y2",
    "cx",
    "cy",
    "r",
    "rx",
    "width",
    "height",
    "points",
    "d",
    "data-box",
    "transform",
];

/// A coordinate as the pictures write it: a whole number or one decimal (not `0`), no
/// leading zero, no `-0`.
fn is_tenth(t: &str) -> bool {
    let digits = t.strip_prefix('-').unwrap_or(t);
    let (int, frac) = match digits.split_once('.') {
        Some((i, f)) => (i, Some(f)),
        None => (digits, None),
    };
    let int_ok = !int.is_empty()
        && int.bytes().all(|b| b.is_ascii_digit())
        && (int == "0" || !int.starts_with('0'));
    let frac_ok = frac.is_none_or(|f| f.len() == 1 && f != "0" && f.as_bytes()[0].is_ascii_digit());
    int_ok && frac_ok && t != "-0"
}

/// A length or time as short text: a whole number, or up to three decimals without trailing
/// zeros.
fn is_short(t: &str) -> bool {
    let digits = t.strip_prefix('-').unwrap_or(t);
    match digits.split_once('.') {
        None => !digits.is_empty() && digits.bytes().all(|b| b.is_ascii_digit()),
        Some((i, f)) => {
            !i.is_empty()
                && (i.bytes().chain(f.bytes())).all(|b| b.is_ascii_digit())
                && (1..=3).contains(&f.len())
                && !f.ends_with('0')
        }
    }
}

/// Every coordinate of `svg` is written as a tenth.
#[track_caller]
fn assert_coordinates_short(what: &str, svg: &str) {
    let mut seen = 0;
    for e in elements(svg) {
        for (name, value) in &e.attributes {
            if !COORDINATES.contains(&name.as_str()) {
                continue;
            }
            for t in number_tokens(value) {
                assert!(is_tenth(t), "{what}: <{} {name}={value:?}>: {t}", e.name);
                seen += 1;
            }
        }
    }
    assert!(seen > 100, "{what}: {seen} coordinates");
}

/// The smallest of 1, 2 or 5 times a power of ten that is at least `raw` (to 0.1%).
fn round_step(raw: f64) -> f64 {
    (-6..=6)
        .flat_map(|k| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(k)))
        .find(|s| *s >= raw * 0.999)
        .unwrap()
}

/// A scene with every XML special character in its names: the scene's, a part's, a UAV's.
const NAMES: &str = r#"
name = "a<b&'c\">"
[[location]]
id = 1
kind = "stock"
position = [1.0, 0.5, 0.0]
[[location]]
id = 2
kind = "assembly"
position = [0.0, 0.0, 0.6]
[[location]]
id = 3
kind = "home"
position = [1.5, -0.5, 0.0]
[[uav]]
name = "u<1>&'2\""
home = 3
payload = 1.0
speed = 1.0
battery = 600.0
[[part]]
name = "p<&'\">q"
shape = { box = [0.2, 0.2, 0.1] }
position = [0.0, 0.0, 0.05]
mass = 0.5
stock = 1
assembly_location = 2
"#;

#[test]
fn names_are_escaped_in_every_picture() {
    let scene = scene::parse(NAMES, "names.toml", ".".as_ref()).unwrap();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let solids = Solids::of(&scene).unwrap();
    let site = site::svg(&scene, &solids, &Default::default(), &Default::default());
    let drawing = structure::svg(&scene, &solids, &plan, None, &Default::default());
    let graph = graph::svg(&plan);
    // Written with the five entities, read back as the names.
    for (what, svg, names) in [
        ("site", &site, &["a<b&'c\">", "u<1>&'2\""][..]),
        ("structure", &drawing, &["p<&'\">q"][..]),
        ("graph", &graph, &["p<&'\">q"][..]),
    ] {
        let read = elements(svg);
        for name in names {
            let escaped = name
                .replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('>', "&gt;")
                .replace('"', "&quot;")
                .replace('\'', "&apos;");
            assert!(svg.contains(&escaped), "{what}: {escaped} not written");
            let shown = read
                .iter()
                .any(|e| e.text.contains(name) || e.attributes.iter().any(|(_, v)| v == name));
            assert!(shown, "{what}: {name} not read back");
        }
    }
    assert_eq!(
        drawing
            .matches(r#"class="part" data-part="p&lt;&amp;&apos;&quot;&gt;q""#)
            .count(),
        plan.levels().len() + 1,
        "the part's group in the view and in each frame of the strip"
    );
}

#[test]
fn coordinates_are_tenths_written_short() {
    let m = arcas11();
    let options = [
        ReportOptions::default(),
        ReportOptions {
            colour: Colouring::Uav,
        },
    ];
    for o in &options {
        for name in ["site.svg", "structure.svg"] {
            assert_coordinates_short(name, &report_file(m, name, o));
        }
    }
    assert_coordinates_short("graph", &graph::svg(&m.assembly.plan));
    let scene = scene::parse(NAMES, "names.toml", ".".as_ref()).unwrap();
    let solids = Solids::of(&scene).unwrap();
    assert_coordinates_short(
        "small site",
        &site::svg(&scene, &solids, &Default::default(), &Default::default()),
    );
}

#[test]
fn the_site_draws_each_location_at_its_place_to_a_twentieth_of_a_pixel() {
    let m = arcas11();
    let svg = report_file(m, "site.svg", &ReportOptions::default());
    let [a, b, s] = world(&elements(&svg));
    let mut checked = 0;
    for e in elements(&svg) {
        if e.get("class") != Some("location") || e.within("inset") {
            continue;
        }
        let Ok(id) = e.get("data-id").unwrap().parse::<u32>() else {
            continue; // several ids at one place
        };
        let p = m.scene.location(id).unwrap().position;
        let (x, y) = (a + s * p.x, b - s * p.y);
        let [x0, y0, x1, y1] = e.numbers("data-box")[..] else {
            panic!("{e:?}");
        };
        // Each side rounded to the nearest tenth: their mean within a twentieth.
        let near = |drawn: f64, exact: f64| (drawn - exact).abs() <= 0.05 + 1e-9;
        assert!(
            near((x0 + x1) / 2.0, x) && near((y0 + y1) / 2.0, y),
            "location {id} at {x}, {y}: {e:?}"
        );
        checked += 1;
    }
    assert!(checked >= 10, "{checked} locations");
}

/// The length (metres) and pixel width of the site map's own scale bar, and its label.
fn scale_bar(svg: &str) -> (f64, String) {
    let all = elements(svg);
    let bar: Vec<&Element> = all
        .iter()
        .filter(|e| e.within("scale-bar") && !e.within("inset"))
        .collect();
    let width: f64 = bar
        .iter()
        .filter(|e| e.name == "rect")
        .map(|e| e.numbers("width")[0])
        .sum();
    let label = bar
        .iter()
        .rev()
        .find(|e| e.name == "text")
        .unwrap()
        .text
        .clone();
    (width, label)
}

#[test]
fn the_scale_bar_is_a_round_length_labelled_short() {
    let scene = scene::parse(NAMES, "names.toml", ".".as_ref()).unwrap();
    let solids = Solids::of(&scene).unwrap();
    let small = site::svg(&scene, &solids, &Default::default(), &Default::default());
    let large = report_file(arcas11(), "site.svg", &ReportOptions::default());
    let mut lengths = Vec::new();
    for svg in [&small, &large] {
        let [.., s] = world(&elements(svg));
        let (width, label) = scale_bar(svg);
        let len = round_step(110.0 / s);
        let number = label.strip_suffix(" m").unwrap();
        assert!(is_short(number), "{label}");
        assert!(
            (number.parse::<f64>().unwrap() - len).abs() < 1e-9,
            "{label}: {len}"
        );
        // Two halves, each rounded to a tenth.
        assert!(
            (width - len * s).abs() <= 0.1 + 1e-9,
            "{width} px for {len} m"
        );
        lengths.push(len);
    }
    assert!(lengths[0] < 1.0 && lengths[1] >= 1.0, "{lengths:?}");
}

/// Tableau 10, the first ten UAVs' colours.
const TABLEAU: [&str; 10] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf",
    "#bcbd22", "#7f7f7f",
];

/// `#rrggbb` as RGB.
fn rgb(hex: &str) -> [u8; 3] {
    assert!(
        hex.len() == 7 && hex.starts_with('#') && hex[1..].bytes().all(|b| b.is_ascii_hexdigit()),
        "not #rrggbb: {hex}"
    );
    [1, 3, 5].map(|i| u8::from_str_radix(&hex[i..i + 2], 16).unwrap())
}

fn hex(c: [u8; 3]) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// `c` lit by `light`: darker below 1 (towards black), lighter above (towards white).
fn shade(c: [u8; 3], light: f64) -> [u8; 3] {
    c.map(|v| {
        let v = v as f64;
        let lit = if light <= 1.0 {
            v * light
        } else {
            v + (255.0 - v) * (light - 1.0)
        };
        lit.round() as u8
    })
}

/// Whether `fill` is `c` under some light from 0.55 to 1.15 (the faces' range).
fn lit_from(fill: &str, c: [u8; 3]) -> bool {
    let fill = rgb(fill);
    (0..=1200).any(|k| shade(c, 0.55 + k as f64 * 0.0005) == fill)
}

/// The text colour that reads on `c`: black on light colours (luma above 140), white on dark.
fn ink(c: [u8; 3]) -> &'static str {
    let luma = 0.299 * c[0] as f64 + 0.587 * c[1] as f64 + 0.114 * c[2] as f64;
    if luma > 140.0 { "#111" } else { "#fff" }
}

fn luma(c: [u8; 3]) -> f64 {
    0.299 * c[0] as f64 + 0.587 * c[1] as f64 + 0.114 * c[2] as f64
}

/// arcas11's mission scene with `n` UAVs (named uav1.., based at its homes in turn).
fn fleet(n: usize) -> Scene {
    let mut scene = scene::arcas11_mission();
    let homes: Vec<u32> = scene.uavs.iter().map(|u| u.home).collect();
    let model = scene.uavs[0].clone();
    scene.uavs = (0..n)
        .map(|k| scene::Uav {
            name: format!("uav{}", k + 1),
            home: homes[k % homes.len()],
            ..model.clone()
        })
        .collect();
    scene
}

#[test]
fn each_uav_has_its_colour_in_every_picture() {
    let scene = fleet(13);
    let solids = Solids::of(&scene).unwrap();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let site = elements(&site::svg(
        &scene,
        &solids,
        &Default::default(),
        &Default::default(),
    ));
    let routes: Vec<(&str, &str)> = site
        .iter()
        .filter(|e| e.get("class") == Some("route"))
        .map(|e| (e.get("data-uav").unwrap(), e.get("stroke").unwrap()))
        .collect();
    let names: Vec<&str> = scene.uavs.iter().map(|u| u.name.as_str()).collect();
    assert_eq!(routes.iter().map(|r| r.0).collect::<Vec<_>>(), names);
    let colours: Vec<&str> = routes.iter().map(|r| r.1).collect();
    assert_eq!(colours[..10], TABLEAU);
    for (i, c) in colours.iter().enumerate() {
        rgb(c);
        assert!(
            !colours[..i].contains(c),
            "uav{} has uav{}'s colour {c}",
            i + 1,
            colours[..i].iter().position(|d| d == c).unwrap() + 1
        );
    }
    // The structure's legend (coloured by UAV) gives each UAV the site's colour.
    let options = StructureOptions {
        colour: Colouring::Uav,
        ..Default::default()
    };
    let drawing = elements(&structure::svg(&scene, &solids, &plan, None, &options));
    let legend: Vec<&Element> = drawing.iter().filter(|e| e.within("legend")).collect();
    for (name, colour) in &routes {
        let k = legend
            .iter()
            .position(|e| e.name == "text" && e.text == *name)
            .unwrap_or_else(|| panic!("{name} not in the legend"));
        assert_eq!(legend[k - 1].get("fill"), Some(*colour), "{name}");
    }
}

/// Per part: the fills and strokes of the polygons drawn for it in the structure's view.
fn faces(svg: &[Element], part: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut current: Option<&str> = None;
    for e in svg {
        if e.within("strip") {
            break;
        }
        if e.get("class") == Some("part") {
            current = e.get("data-part");
        } else if e.name == "polygon" && e.within("part") && current == Some(part) {
            let fill = e.get("fill").unwrap().to_string();
            out.push((fill, e.get("stroke").unwrap_or_default().to_string()));
        }
    }
    out
}

#[test]
fn faces_are_shaded_from_their_uavs_colour() {
    let m = arcas11();
    let svg = elements(&report_file(
        m,
        "structure.svg",
        &ReportOptions {
            colour: Colouring::Uav,
        },
    ));
    let index = |uav: &str| m.scene.uavs.iter().position(|u| u.name == uav).unwrap();
    let mut plain = 0;
    for p in &m.allocation.parts {
        let [u] = &p.uavs[..] else { continue };
        let c = rgb(TABLEAU[index(u)]);
        let drawn = faces(&svg, &p.part);
        assert!(!drawn.is_empty(), "{} drawn", p.part);
        for (fill, stroke) in drawn {
            assert!(
                lit_from(&fill, c),
                "{}: {fill} is not {} lit",
                p.part,
                hex(c)
            );
            assert_eq!(stroke, hex(shade(c, 0.45)), "{}'s edges", p.part);
        }
        plain += 1;
    }
    assert!(plain >= 4, "{plain} parts carried by one UAV");
}

/// Per level: the colour the structure's legend gives it.
fn legend_levels(svg: &[Element]) -> Vec<String> {
    let legend: Vec<&Element> = svg.iter().filter(|e| e.within("legend")).collect();
    legend
        .windows(2)
        .filter(|w| w[1].name == "text" && w[1].text.starts_with("level "))
        .map(|w| w[0].get("fill").unwrap().to_string())
        .collect()
}

#[test]
fn levels_go_from_dark_to_light_and_their_text_reads() {
    let m = arcas11();
    let drawing = elements(&report_file(m, "structure.svg", &ReportOptions::default()));
    let levels = legend_levels(&drawing);
    assert_eq!(levels.len(), m.assembly.plan.levels().len());
    assert!(levels.len() >= 3);
    let lumas: Vec<f64> = levels.iter().map(|c| luma(rgb(c))).collect();
    assert!(
        lumas.windows(2).all(|w| w[0] < w[1]),
        "higher levels lighter: {levels:?}"
    );
    // The dependency graph colours each node as the structure's legend colours its level,
    // and writes its name in the ink that reads on it.
    let graph = elements(&graph::svg(&m.assembly.plan));
    let mut nodes = 0;
    for (k, level) in m.assembly.plan.levels().iter().enumerate() {
        for part in level {
            let at = graph
                .iter()
                .position(|e| e.get("class") == Some("node") && e.get("data-part") == Some(part))
                .unwrap_or_else(|| panic!("no node of {part}"));
            let rect = graph[at..].iter().find(|e| e.name == "rect").unwrap();
            let text = graph[at..].iter().find(|e| e.name == "text").unwrap();
            assert_eq!(rect.get("fill"), Some(levels[k].as_str()), "{part}");
            assert_eq!(text.get("fill"), Some(ink(rgb(&levels[k]))), "{part}");
            // The structure paints the part from its level's colour.
            for (fill, stroke) in faces(&drawing, part) {
                assert!(lit_from(&fill, rgb(&levels[k])), "{part}: {fill}");
                assert_eq!(stroke, hex(shade(rgb(&levels[k]), 0.45)));
            }
            nodes += 1;
        }
    }
    assert_eq!(nodes, m.scene.parts.len());
    assert!(
        levels.iter().any(|c| ink(rgb(c)) == "#fff")
            && levels.iter().any(|c| ink(rgb(c)) == "#111"),
        "white on the dark levels, black on the light ones: {levels:?}"
    );
    // A structure of one level takes the middle of the ramp (viridis' blue, #2c718e).
    let scene = scene::parse(NAMES, "names.toml", ".".as_ref()).unwrap();
    let plan = aerie::assembly::plan(&scene).unwrap().plan;
    let solids = Solids::of(&scene).unwrap();
    let one = elements(&structure::svg(
        &scene,
        &solids,
        &plan,
        None,
        &Default::default(),
    ));
    assert_eq!(legend_levels(&one), ["#2c718e"]);
}
