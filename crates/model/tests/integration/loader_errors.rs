//! Bad model files are rejected with the file, line and field.

use std::path::Path;

use hand_model::{InputError, Model, thesis_model_yaml};

fn load(text: &str) -> InputError {
    Model::from_yaml(Path::new("bad.yaml"), text).expect_err("the model should be rejected")
}

/// The default model with the first occurrence of `from` replaced.
fn edited(from: &str, to: &str) -> String {
    let text = thesis_model_yaml();
    assert!(text.contains(from), "the default model has no {from:?}");
    text.replacen(from, to, 1)
}

/// The default model with `share: <share>` added to its control point written `point`.
fn with_share(point: &str, share: &str) -> String {
    let shared = format!("{}, share: {share}}}", point.trim_end_matches('}'));
    edited(point, &shared)
}

fn line_of(text: &str, needle: &str) -> u64 {
    text.lines().position(|l| l.contains(needle)).unwrap() as u64 + 1
}

#[test]
fn a_body_s_two_axes_must_not_be_parallel() {
    // The wrist's abduction axis turned to 3 degrees from its flexion axis.
    let text = edited(
        "axis: [0.022609, 0.057270, -0.998103]",
        "axis: [0.033757, 0.997745, 0.110000]",
    );
    let e = load(&text);
    assert_eq!(e.field, "bodies[1].joints[1].axis", "{e}");
    assert_eq!(e.pos.line, line_of(&text, "0.110000"));
    assert!(
        e.message
            .contains("`wrist.abduction`'s axis is 3.0 degrees from `wrist.flexion`'s")
            && e.message.contains("at least 5 degrees apart"),
        "{e}"
    );
}

#[test]
fn unknown_bone() {
    let text = edited("{bone: lsul027, at: [866.56", "{bone: lsul099, at: [866.56");
    let e = load(&text);
    assert_eq!(e.pos.line, line_of(&text, "lsul099"));
    assert_eq!(e.field, "muscles[0].points[0].bone");
    assert!(e.message.contains("unknown bone `lsul099`"), "{e}");
    assert!(e.to_string().starts_with("bad.yaml:"), "{e}");
}

#[test]
fn too_few_control_points() {
    let text = thesis_model_yaml();
    let start = text.find("  - id: mla005k\n").unwrap();
    let points = text[start..].find("    points:\n").unwrap() + start + "    points:\n".len();
    let mut lines = text[points..].lines();
    let keep: Vec<&str> = lines.by_ref().take(3).collect();
    let rest_start = text[points..]
        .lines()
        .take_while(|l| l.starts_with("      - "))
        .map(|l| l.len() + 1)
        .sum::<usize>()
        + points;
    let cut = format!(
        "{}{}\n{}",
        &text[..points],
        keep.join("\n"),
        &text[rest_start..]
    );
    let e = load(&cut);
    assert!(
        e.message.contains("has 3 control points") && e.message.contains("at least 4"),
        "{e}"
    );
    assert!(e.field.ends_with(".points"), "{e}");
    assert!(e.pos.line > 0);
}

#[test]
fn duplicate_muscle_id() {
    let text = edited("  - id: mla005r\n", "  - id: mla005k\n");
    let e = load(&text);
    assert!(e.message.contains("duplicate muscle id `mla005k`"), "{e}");
    assert_eq!(
        e.pos.line,
        text.lines()
            .enumerate()
            .filter(|(_, l)| *l == "  - id: mla005k")
            .nth(1)
            .unwrap()
            .0 as u64
            + 1
    );
}

#[test]
fn missing_field() {
    let text = edited("  - id: mla007\n", "  - name: mla007\n");
    let e = load(&text);
    assert!(e.pos.line > 0, "{e}");
    assert!(e.field == "name" || e.field == "id", "{e}");
    assert!(e.to_string().contains("bad.yaml:"), "{e}");
}

#[test]
fn unknown_group_member_suggests_names() {
    let text = edited("muscles: [mla013]", "muscles: [mla031]");
    let e = load(&text);
    assert!(
        e.message.contains("unknown muscle `mla031`") && e.message.contains("did you mean"),
        "{e}"
    );
}

#[test]
fn bad_range() {
    let text = edited("range: [-45, 90]", "range: [10, 90]");
    let e = load(&text);
    assert!(
        e.field.ends_with(".range") && e.message.contains("low <= 0"),
        "{e}"
    );
}

#[test]
fn negative_hill_parameter() {
    let text = edited(
        "  - id: mla007\n",
        "  - id: mla007\n    hill: {k_max: -1}\n",
    );
    let e = load(&text);
    assert_eq!(e.field, "muscles[0].hill.k_max");
    assert!(e.message.contains(">= 0"), "{e}");
}

#[test]
fn non_finite_control_point() {
    let text = edited("{bone: lsul027, at: [866.56", "{bone: lsul027, at: [.nan");
    let e = load(&text);
    assert_eq!(e.field, "muscles[0].points[0].at");
    assert_eq!(e.pos.line, line_of(&text, ".nan"));
}

#[test]
fn muscle_volume_fields_out_of_range() {
    // The first muscle is mla007; its pcsa line comes first.
    for (to, field, hint) in [
        (
            "pcsa: -1 #",
            "muscles[0].pcsa",
            "greater than 0 and less than 500",
        ),
        ("pcsa: .nan #", "muscles[0].pcsa", "greater than 0"),
        (
            "pcsa: 0.279\n    junction: 1.5 #",
            "muscles[0].junction",
            "less than 1",
        ),
    ] {
        let text = edited("pcsa: 0.279 #", to);
        let e = load(&text);
        assert_eq!(e.field, field, "{e}");
        assert!(e.message.contains(hint), "{e}");
        let needle = if field.ends_with("junction") {
            "junction:"
        } else {
            "pcsa:"
        };
        assert_eq!(e.pos.line, line_of(&text, needle), "{e}");
    }
    // In range, they load.
    let text = edited("pcsa: 0.279 #", "pcsa: 2.5\n    junction: 0.4 #");
    let model = Model::from_yaml(Path::new("ok.yaml"), &text).unwrap();
    assert_eq!(model.muscles[0].pcsa, Some(2.5));
    assert_eq!(model.muscles[0].junction, Some(0.4));
}

#[test]
fn a_link_needs_a_mass_and_two_hinges() {
    let text = edited(
        "    parent: forearm\n",
        "    parent: forearm\n    link_mass: 0\n",
    );
    let e = load(&text);
    assert_eq!(e.field, "bodies[1].link_mass", "{e}");
    assert_eq!(e.pos.line, line_of(&text, "link_mass: 0"));
    assert!(e.message.contains("not a link mass"), "{e}");
    let text = edited(
        "  - name: thumb.proximal\n    parent: palm\n",
        "  - name: thumb.proximal\n    parent: palm\n    link_mass: 0.001\n",
    );
    let e = load(&text);
    assert_eq!(e.field, "bodies[2].link_mass", "{e}");
    assert!(e.message.contains("only a body with two hinges"), "{e}");
}

#[test]
fn a_fingertip_must_lie_within_bounds() {
    let text = edited(
        "  - name: thumb.distal\n",
        "  - name: thumb.distal\n    tip: [1e9, 0, 0]\n",
    );
    let e = load(&text);
    assert_eq!(e.field, "bodies[3].tip", "{e}");
    assert_eq!(e.pos.line, line_of(&text, "tip: [1e9"));
}

#[test]
fn a_share_of_a_turn_lies_strictly_between_0_and_1_on_a_body_turning_about_one_point() {
    let thumb_tip = "{bone: lsul027, at: [866.56, -1617.04, 49.32]}";
    let text = with_share(thumb_tip, "1.5");
    let e = load(&text);
    assert_eq!(e.field, "muscles[0].points[0].share", "{e}");
    assert_eq!(e.pos.line, line_of(&text, "share: 1.5"));
    assert!(e.message.contains("strictly between 0 and 1"), "{e}");
    // The palm turns on the wrist's two hinges, through one point: a share of their turn is
    // accepted; moved apart, a share of which turn about which point?
    let palm = "{bone: lsul015, at: [876.65, -1578.60, 126.73]}";
    let model = Model::from_yaml(Path::new("ok.yaml"), &with_share(palm, "0.5")).unwrap();
    let wrist = model.joint("wrist.flexion").unwrap().1.position;
    assert!(model.muscles.iter().any(|m| m.points.iter().any(|p| {
        p.share
            .is_some_and(|s| s.pivot == wrist && s.fraction == 0.5)
    })));
    let apart = with_share(palm, "0.5").replacen(
        "{name: wrist.abduction, position: [772.689,",
        "{name: wrist.abduction, position: [773.689,",
        1,
    );
    let e = load(&apart);
    assert!(e.field.ends_with(".share"), "{e}");
    assert!(
        e.message
            .contains("has 2 hinge(s) through different points"),
        "{e}"
    );
    // A share the model accepts turns the point through that share of the hinge angle.
    let text = with_share(thumb_tip, "0.5");
    let model = Model::from_yaml(Path::new("ok.yaml"), &text).unwrap();
    let p = model.muscles[0].points[0];
    let ip = model
        .joints()
        .position(|(_, j)| j.name == "thumb.ip")
        .unwrap();
    let mut q = vec![0.0; model.dof()];
    q[ip] = 0.8;
    let transforms = hand_model::pose::body_transforms(&model, &q);
    let half = hand_model::pose::point_position(&p, &transforms);
    q[ip] = 0.4;
    let whole = hand_model::pose::body_transforms(&model, &q)[p.body.index()].apply(p.rest);
    assert!(half.distance(whole) < 1e-3, "{half} vs {whole}");
}

#[test]
fn a_pulley_holds_a_point_between_the_attachments_without_a_share_on_a_body_turning_about_one_point()
 {
    let (thumb_tip, next) = (
        "{bone: lsul027, at: [866.56, -1617.04, 49.32]}",
        "{bone: lsul027, at: [864.58, -1618.53, 50.52]}",
    );
    let with_pulley = |point: &str, extra: &str| {
        let held = format!("{}, pulley: true{extra}}}", point.trim_end_matches('}'));
        edited(point, &held)
    };
    let text = with_pulley(thumb_tip, "");
    let e = load(&text);
    assert_eq!(e.field, "muscles[0].points[0].pulley", "{e}");
    assert_eq!(e.pos.line, line_of(&text, "pulley: true"));
    assert!(e.message.contains("first and last points"), "{e}");
    let e = load(&with_pulley(next, ", share: 0.5"));
    assert_eq!(e.field, "muscles[0].points[1].pulley", "{e}");
    assert!(
        e.message.contains("give one of `share` and `pulley`"),
        "{e}"
    );
    // The palm turns on the wrist's two hinges: moved apart, a pulley about which point?
    let palm = "{bone: lsul015, at: [876.65, -1578.60, 126.73]}";
    let apart = with_pulley(palm, "").replacen(
        "{name: wrist.abduction, position: [772.689,",
        "{name: wrist.abduction, position: [773.689,",
        1,
    );
    let e = load(&apart);
    assert!(e.field.ends_with(".pulley"), "{e}");
    assert!(
        e.message
            .contains("has 2 hinge(s) through different points; a pulley needs"),
        "{e}"
    );
    // Accepted, it holds the point to the thumb's proximal phalanx about the IP, in the
    // direction from its neighbours, and rests where it is written.
    let model = Model::from_yaml(Path::new("ok.yaml"), &with_pulley(next, "")).unwrap();
    let p = model.muscles[0].points[1];
    let pulley = p.pulley.expect("a pulley");
    let (_, ip) = model.joint("thumb.ip").unwrap();
    assert_eq!(pulley.pivot, ip.position);
    assert_eq!(pulley.parent, model.body("thumb.proximal").unwrap());
    let rest = model.muscles[0]
        .points
        .iter()
        .map(|p| p.rest)
        .collect::<Vec<_>>();
    assert!(pulley.along.distance((rest[0] - rest[2]).normalize()) < 1e-6);
    let transforms = hand_model::pose::body_transforms(&model, &vec![0.0; model.dof()]);
    assert!(hand_model::pose::point_position(&p, &transforms).distance(p.rest) < 1e-4);
}

#[test]
fn only_the_first_of_two_hinges_tightens_and_by_a_factor_of_at_least_1() {
    let wrist = "range: [-70, 80]}";
    let text = edited(wrist, "range: [-70, 80], tightens_in_flexion: 0.5}");
    let e = load(&text);
    assert_eq!(e.field, "bodies[1].joints[0].tightens_in_flexion", "{e}");
    assert_eq!(e.pos.line, line_of(&text, "tightens_in_flexion: 0.5"));
    assert!(e.message.contains(">= 1"), "{e}");
    let index = "{name: index.mcp, position: [868.552, -1603.970, 113.032], axis: [-0.016515, 0.999795, -0.011760], range: [-45, 90]}";
    let text = edited(
        index,
        &index.replace(
            "range: [-45, 90]",
            "range: [-45, 90], tightens_in_flexion: 3",
        ),
    );
    let e = load(&text);
    assert!(e.field.ends_with(".tightens_in_flexion"), "{e}");
    assert!(e.message.contains("not the first of two hinges"), "{e}");
    // On the wrist's first hinge it is accepted.
    let text = edited(wrist, "range: [-70, 80], tightens_in_flexion: 2}");
    let model = Model::from_yaml(Path::new("ok.yaml"), &text).unwrap();
    assert_eq!(
        model.joint("wrist.flexion").unwrap().1.tightens_in_flexion,
        Some(2.0)
    );
}

#[test]
fn a_tracking_weight_is_a_positive_number() {
    let wrist = "range: [-70, 80]}";
    let text = edited(wrist, "range: [-70, 80], tracking_weight: -2}");
    let e = load(&text);
    assert_eq!(e.field, "bodies[1].joints[0].tracking_weight", "{e}");
    assert_eq!(e.pos.line, line_of(&text, "tracking_weight: -2"));
    assert!(e.message.contains("finite number > 0"), "{e}");
    let text = edited(wrist, "range: [-70, 80], tracking_weight: 1.5}");
    let model = Model::from_yaml(Path::new("ok.yaml"), &text).unwrap();
    assert_eq!(
        model.joint("wrist.flexion").unwrap().1.tracking_weight,
        Some(1.5)
    );
    assert_eq!(
        model.joint("wrist.abduction").unwrap().1.tracking_weight,
        None
    );
}
