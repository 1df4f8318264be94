//! The heel strike's posture and relabel are checked with numbers at the defaults: a posture that
//! does not put the striking foot on the ground, and a relabel after which the walker is another
//! walker (one leg of mass 2 m swapped with a leg of mass m), are refused at their lines instead
//! of giving an impact map and an eps of some other walker (eps 0.699 where this walker's kinetic
//! energies before and after the strike give 0.753). Most are the compass gait edited in one
//! place; the others say which model they edit.

use walker_derive::model::parse_model;

const FILE: &str = "compass_gait.toml";

fn compass_gait() -> String {
    model_text("../models/compass_gait.toml")
}

/// The text of the model file at `path`, relative to this crate.
fn model_text(path: &str) -> String {
    let path = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// The compass gait with `from` (which occurs once) replaced by `to`.
fn edited(src: &str, from: &str, to: &str) -> String {
    assert_eq!(src.matches(from).count(), 1, "{from:?} must occur once");
    src.replace(from, to)
}

fn derives(src: &str) -> Result<(), String> {
    derives_as(FILE, src)
}

/// [`derives`] for the model file `file`.
fn derives_as(file: &str, src: &str) -> Result<(), String> {
    let model = parse_model(file, src).map_err(|e| e.to_string())?;
    walker_derive::derive_equations(&model)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// The compass gait's relabel line.
const RELABEL: &str = "relabel = { theta1 = \"leg2.theta\", theta2 = \"leg1.theta\" }";

/// The compass gait with its relabel line replaced by `relabel`.
fn with_relabel(relabel: &str) -> String {
    edited(&compass_gait(), RELABEL, relabel)
}

/// The error `e` blames the relabel entry `entry` and suggests `entry = "suggestion"`.
fn assert_blames(e: &str, entry: &str, suggestion: &str) {
    assert!(
        e.contains(&format!("the relabel entry `{entry}` is the one at fault"))
            && e.contains(&format!("`{entry} = \"{suggestion}\"` (")),
        "{e}"
    );
}

/// `FILE:LINE:` of the first occurrence of `needle` in `src`.
fn at_line_of(src: &str, needle: &str) -> String {
    let at = src.find(needle).expect("needle in the model");
    format!("{FILE}:{}:", src[..at].matches('\n').count() + 1)
}

/// `FILE:LINE:COLUMN:` of the first occurrence of `needle` in `src` (columns from 1).
fn at_column_of(src: &str, needle: &str) -> String {
    let at = src.find(needle).expect("needle in the model");
    let line_start = src[..at].rfind('\n').map_or(0, |i| i + 1);
    format!(
        "{FILE}:{}:{}:",
        src[..at].matches('\n').count() + 1,
        src[line_start..at].chars().count() + 1
    )
}

const LEG1: &str = "name = \"leg1\"\nmass = \"m\"\ninertia = \"0\"";
const LEG2: &str = "name = \"leg2\"\nmass = \"m\"\ninertia = \"0\"";

#[test]
fn a_relabel_that_swaps_unequal_legs_is_refused_at_the_relabel() {
    let plain = compass_gait();
    derives(&plain).unwrap();
    // (An inertia on one leg alone, whose mass distribution is the same after the swap, is
    // refused by its kinetic energy: the next test.)
    for (leg, says) in [
        (
            "name = \"leg1\"\nmass = \"2*m\"\ninertia = \"0\"",
            "its mass is 25 kg",
        ),
        (
            "name = \"leg1\"\nmass = \"m + 0.5\"\ninertia = \"m*0.01\"",
            "kg m^2 before the relabel",
        ),
    ] {
        let src = edited(&plain, LEG1, leg);
        let e = derives(&src).expect_err(leg);
        assert!(e.starts_with(&at_line_of(&src, "relabel = {")), "{e}");
        assert!(e.contains("is not the walker before it"), "{e}");
        assert!(e.contains(says), "{e}");
        assert!(
            e.contains("whose swapped legs differ (in mass, inertia or length) cannot swap them"),
            "{e}"
        );
        // No one entry is at fault: the walker cannot swap its legs.
        assert!(!e.contains("is the one at fault"), "{e}");
        // Both legs alike: the same walker after the strike.
        let both = edited(&src, LEG2, &leg.replace("leg1", "leg2"));
        derives(&both).unwrap_or_else(|e| panic!("{leg}: {e}"));
    }
    // The centre of mass seen from the new stance foot moves through the relabel: the heavy
    // leg, behind before the strike, is ahead after it.
    let src = edited(
        &plain,
        LEG1,
        "name = \"leg1\"\nmass = \"2*m\"\ninertia = \"0\"",
    );
    let e = derives(&src).unwrap_err();
    let x: Vec<f64> = e
        .match_indices("x = ")
        .filter_map(|(i, _)| {
            e[i + 4..]
                .split(' ')
                .next()
                .and_then(|v| v.parse::<f64>().ok())
        })
        .take(2)
        .collect();
    assert_eq!(x.len(), 2, "{e}");
    assert!((x[0] - x[1]).abs() > 1e-3, "{e}");
}

/// An inertia on one leg alone: the legs' masses are equal and at mirrored places, so the mass
/// distribution seen from the new stance foot is the same after the swap, but the inertia then
/// turns with the other leg. Simulated, such a model gave a period-1 cycle of 0.733 s (0.765 s
/// with the inertia on the other leg) for a walker whose gait is period 2 (steps of 0.759 and
/// 0.716 s, an independent check). The kinetic energy about the centre of mass, moving with the
/// same rates before and after the relabel, tells them apart: refused at the relabel, with no
/// entry to blame; the same inertia on both legs derives, and so do the crossed frames with
/// theirs on both frames but not with one frame's doubled.
#[test]
fn an_inertia_on_one_leg_alone_is_refused_by_the_kinetic_energy() {
    let plain = compass_gait();
    let one = edited(
        &plain,
        LEG1,
        "name = \"leg1\"\nmass = \"m\"\ninertia = \"0.1\"",
    );
    let e = derives(&one).unwrap_err();
    assert!(e.starts_with(&at_line_of(&one, "relabel = {")), "{e}");
    assert!(e.contains("is not the walker before it"), "{e}");
    assert!(
        e.contains("its kinetic energy about its centre of mass is"),
        "{e}"
    );
    assert!(!e.contains("is the one at fault"), "{e}");
    // The energies quoted differ by J (w1^2 - w2^2) / 2 for the rates quoted: the inertia turns
    // with theta1 before and with theta2 after (leg1 is then the new stance leg, whose angle
    // theta1 takes the old swing leg's).
    let number_after = |key: &str| -> f64 {
        let at = e.find(key).unwrap_or_else(|| panic!("{key} in {e}")) + key.len();
        let end = e[at..].find([',', ' ']).map_or(e.len(), |k| at + k);
        e[at..end]
            .parse()
            .unwrap_or_else(|_| panic!("{key} in {e}"))
    };
    let (w1, w2) = (number_after("theta1' = "), number_after("theta2' = "));
    let joules: Vec<f64> = e
        .match_indices(" J ")
        .filter_map(|(i, _)| e[..i].rsplit(' ').next()?.parse::<f64>().ok())
        .collect();
    assert_eq!(joules.len(), 2, "{e}");
    let expected = 0.5 * 0.1 * (w1 * w1 - w2 * w2);
    assert!(
        expected.abs() > 1e-3 && ((joules[0] - joules[1]) - expected).abs() < 1e-5,
        "{e}: {joules:?} against a difference of {expected}"
    );
    let both = edited(
        &one,
        LEG2,
        "name = \"leg2\"\nmass = \"m\"\ninertia = \"0.1\"",
    );
    derives(&both).unwrap();

    let frames = model_text("../models/crossed_frames.toml");
    let file = "crossed_frames.toml";
    derives_as(file, &frames).unwrap();
    let frame2 = "name = \"frame2\"";
    let at = frames.find(frame2).unwrap();
    let inertia = at + frames[at..].find("inertia = \"I\"").unwrap();
    let mut one_frame = frames.clone();
    one_frame.replace_range(
        inertia..inertia + "inertia = \"I\"".len(),
        "inertia = \"2*I\"",
    );
    let e = derives_as(file, &one_frame).unwrap_err();
    assert!(
        e.contains("its kinetic energy about its centre of mass is"),
        "{e}"
    );
}

/// A point mass at a joint may be written into either body it joins: the compass gait's hip
/// mass lumped into leg1 (its centre of mass moved toward the hip, its inertia about it by the
/// parallel-axis theorem) is the same walker. Its inertia then turns with leg1 alone, and the
/// kinetic energy still agrees after the swap, since the hip moves alike whichever leg carries
/// it: not refused.
#[test]
fn a_hip_mass_written_into_one_leg_is_not_refused() {
    let plain = compass_gait();
    // leg1 with the hip mass: mass m + mh, centre of mass d = mh b / (m + mh) toward the hip,
    // inertia m d^2 + mh (b - d)^2 about it; the points measured from that centre.
    let d = "(mh*b/(m + mh))";
    let leg1 = format!(
        "name = \"leg1\"\nmass = \"m + mh\"\ninertia = \"m*{d}^2 + mh*(b - {d})^2\"\nangle = \"theta1\"\npoints = {{ foot = [\"-a - {d}\", \"0\"], hip = [\"b - {d}\", \"0\"] }}"
    );
    let src = edited(
        &plain,
        "name = \"leg1\"\nmass = \"m\"\ninertia = \"0\"\nangle = \"theta1\"\npoints = { foot = [\"-a\", \"0\"], hip = [\"b\", \"0\"] }",
        &leg1,
    );
    let hip = "[[body]]\nname = \"hip\"\nmass = \"mh\"\ninertia = \"0\"\nangle = \"0\"\nattach = { point = \"com\", to = \"leg1.hip\" }\n\n";
    let src = edited(&src, hip, "");
    derives(&src).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn a_posture_that_leaves_the_striking_foot_off_the_ground_is_refused_at_the_posture() {
    // Both legs turned a quarter turn: at its descriptor (alpha = (theta1 - theta2)/2), but the
    // swing foot is on the ground only where it is on the stance foot (alpha = 0).
    let posture = "posture = { theta1 = \"alpha + pi/2\", theta2 = \"pi/2 - alpha\" }";
    let src = edited(
        &compass_gait(),
        "posture = { theta1 = \"alpha\", theta2 = \"-alpha\" }",
        posture,
    );
    let e = derives(&src).expect_err(posture);
    assert!(e.starts_with(&at_line_of(&src, "posture = {")), "{e}");
    assert!(
        e.contains("puts the striking contact `leg2_foot` on the ground apart from the stance contact at no value of `alpha` tried"),
        "{e}"
    );
    // Where it came closest, with the foot's place.
    assert!(
        e.contains("it comes closest at alpha = ") && e.contains("z = "),
        "{e}"
    );
}

#[test]
fn every_shipped_model_is_the_same_walker_after_its_strike() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../models");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let src = std::fs::read_to_string(&path).unwrap();
        let model = parse_model(&name, &src).unwrap_or_else(|e| panic!("{e}"));
        walker_derive::derive_equations(&model).unwrap_or_else(|e| panic!("{e}"));
        n += 1;
    }
    assert!(n >= 9, "{n} models");
}

/// A kneed walker's attempt in the one-phase format (`refused/kneed_walker_attempt.toml`): its
/// relabel makes the swing leg's thigh and shank one straight stance leg, which is the walker
/// before the strike only where the knee is straight. Beside that posture (the knee bent by
/// 1e-3 rad) it is another walker, so the velocities it gives are not this walker's: refused at
/// the relabel, with where. (Compiled, `walker cycle` found a fixed point of step length 0.034 m
/// and multiplier -6.22, then every strike ended as a relabel mismatch.)
#[test]
fn a_relabel_that_straightens_a_bent_knee_is_refused_beside_the_posture() {
    let src = model_text("tests/refused/kneed_walker_attempt.toml");
    let file = "kneed_walker_attempt.toml";
    let model = parse_model(file, &src).unwrap_or_else(|e| panic!("{e}"));
    let e = walker_derive::derive_equations(&model)
        .unwrap_err()
        .to_string();
    let at = src.find("relabel = {").unwrap();
    let line = src[..at].matches('\n').count() + 1;
    assert!(e.starts_with(&format!("{file}:{line}:")), "{e}");
    assert!(e.contains("is not the walker before it"), "{e}");
    assert!(e.contains("beside the posture"), "{e}");
    // Not one entry's fault: a straight stance leg cannot be the bent swing leg.
    assert!(!e.contains("is the one at fault"), "{e}");
}

/// A relabel entry with the wrong sign (`theta2 = "-leg2.theta"`) is right at the compass
/// gait's posture (theta2 = -theta1) and wrong beside it, where the velocities go through it:
/// it gave another Xi and eps. Refused.
#[test]
fn a_relabel_right_at_the_posture_alone_is_refused() {
    let src = with_relabel("relabel = { theta1 = \"leg2.theta\", theta2 = \"-leg2.theta\" }");
    let e = derives(&src).unwrap_err();
    assert!(e.starts_with(&at_line_of(&src, "relabel = {")), "{e}");
    assert!(
        e.contains("beside the posture") && e.contains("moved by"),
        "{e}"
    );
    // At the entry at fault, with the coordinate that would make it right.
    assert!(e.starts_with(&at_column_of(&src, "-leg2.theta")), "{e}");
    assert_blames(&e, "theta2", "leg1.theta");
    assert!(
        e.contains("passes this check at each posture tried and beside each"),
        "{e}"
    );
    assert!(
        e.contains("change the relabel entry `theta2` (perhaps to `theta2 = \"leg1.theta\"`)"),
        "{e}"
    );
    // The entry it suggests derives.
    derives(&suggested(&src, &e)).unwrap();
}

/// A relabel entry of the wrong sign at the posture itself (`theta2 = "-leg1.theta"`: the swing
/// leg mirrored) puts the new swing foot elsewhere; the error names that entry, not the first.
#[test]
fn a_relabel_entry_of_the_wrong_sign_is_named() {
    let src = with_relabel("relabel = { theta1 = \"leg2.theta\", theta2 = \"-leg1.theta\" }");
    let e = derives(&src).unwrap_err();
    assert!(e.starts_with(&at_column_of(&src, "-leg1.theta")), "{e}");
    assert!(e.contains("at the posture for alpha"), "{e}");
    // Its value there is minus the one that passes.
    let (gives, would) = blamed_values(&e);
    assert!(gives != 0.0 && (gives + would).abs() < 1e-6, "{e}");
    assert_blames(&e, "theta2", "leg1.theta");
    derives(&suggested(&src, &e)).unwrap();
    // The first entry wrong instead: that one is named.
    let src = with_relabel("relabel = { theta1 = \"-leg2.theta\", theta2 = \"leg1.theta\" }");
    let e = derives(&src).unwrap_err();
    assert!(e.starts_with(&at_column_of(&src, "-leg2.theta")), "{e}");
    assert_blames(&e, "theta1", "leg2.theta");
    derives(&suggested(&src, &e)).unwrap();
}

/// Two entries wrong: no one entry mends the relabel, so none is blamed (the first entry alone
/// made right leaves the second wrong beside the posture).
#[test]
fn a_relabel_wrong_in_two_entries_blames_neither() {
    let src = with_relabel("relabel = { theta1 = \"leg1.theta\", theta2 = \"-leg2.theta\" }");
    let e = derives(&src).unwrap_err();
    assert!(e.contains("is not the walker before it"), "{e}");
    assert!(!e.contains("is the one at fault"), "{e}");
    assert!(e.starts_with(&at_line_of(&src, "relabel = {")), "{e}");
}

/// The kneed walker (three coordinates, relative knee angles, several phases) with its thigh's
/// entry of the wrong sign: that entry is named, with the thigh's angle as the fix, which
/// derives.
#[test]
fn a_kneed_walker_entry_of_the_wrong_sign_is_named() {
    let plain = model_text("../models/kneed_walker.toml");
    let src = edited(
        &plain,
        "theta2 = \"thigh1.theta\"",
        "theta2 = \"-thigh1.theta\"",
    );
    let file = "kneed_walker.toml";
    let e = derives_as(file, &src).unwrap_err();
    assert_blames(&e, "theta2", "thigh1.theta");
    derives_as(file, &suggested(&src, &e)).unwrap();
}

/// A floating walker (crossed_frames_flight: hip position and both frames' angles) whose relabel
/// leaves its stance contact away from where the strike was: the new stance frame turned the
/// wrong way, or by a quarter (the cross looks the same, but the stance equations load another
/// spoke), or shifted the wrong way along the slope. These derived (nothing was compared, or
/// any contact at that place was taken); they are refused, naming the stance contact's place.
#[test]
fn a_floating_walker_relabel_that_moves_the_stance_contact_is_refused() {
    let plain = model_text("../models/crossed_frames_flight.toml");
    let derive = |src: &str| derives_as("crossed_frames_flight.toml", src);
    derive(&plain).unwrap();
    let moved = "the stance contact `frame1_tip0` is, after the relabel, at x = ";
    let src = edited(
        &plain,
        "theta1 = \"frame2.theta\"",
        "theta1 = \"-frame2.theta\"",
    );
    let e = derive(&src).unwrap_err();
    assert!(
        e.contains(moved) && e.contains("where the striking contact `frame2_tip0` was"),
        "{e}"
    );
    assert_blames(&e, "theta1", "frame2.theta");
    for wrong in [
        "theta1 = \"frame2.theta + pi/2\"",
        "theta1 = \"frame2.theta + pi\"",
    ] {
        let src = edited(&plain, "theta1 = \"frame2.theta\"", wrong);
        let e = derive(&src).unwrap_err();
        assert!(e.contains(moved), "{wrong}: {e}");
    }
    let src = edited(
        &plain,
        "x = \"frame2.x - strike.x\"",
        "x = \"frame2.x + strike.x\"",
    );
    let e = derive(&src).unwrap_err();
    assert!(e.contains(moved), "{e}");
}

/// A walker whose stance point is no contact (`derive/tests/models/telescopic_frames.toml`: the
/// stance spoke's tip is pinned but not a contact) is compared by its mass distribution alone:
/// its own relabel passes, one that turns the new stance frame by a quarter about its tip (the
/// hub moves) does not. That derived: nothing at all was compared.
#[test]
fn a_walker_whose_stance_point_is_no_contact_is_compared_by_its_mass() {
    let plain = model_text("tests/models/telescopic_frames.toml");
    let derive = |src: &str| derives_as("telescopic_frames.toml", src);
    derive(&plain).unwrap();
    let turned = edited(
        &plain,
        "theta1 = \"frame2.theta\"",
        "theta1 = \"frame2.theta + pi/2\"",
    );
    let e = derive(&turned).unwrap_err();
    assert!(
        e.contains("is not the walker before it") && e.contains("its mass is"),
        "{e}"
    );
}

/// `src` with the relabel entry the error `e` blames replaced by the one it suggests.
fn suggested(src: &str, e: &str) -> String {
    let at = e.find("(perhaps to `").expect("a suggestion") + "(perhaps to `".len();
    let entry = &e[at..at + e[at..].find('`').unwrap()];
    let coordinate = entry.split(" = ").next().unwrap();
    let line = src
        .lines()
        .find(|l| l.starts_with("relabel = {"))
        .expect("a relabel");
    let from = line.find(&format!("{coordinate} = \"")).unwrap();
    let to = from
        + line[from..]
            .find("\",")
            .or(line[from..].find("\" }"))
            .unwrap()
        + 1;
    src.replace(line, &format!("{}{entry}{}", &line[..from], &line[to..]))
}

/// The blamed entry's value and the value that passes, as the error prints them.
fn blamed_values(e: &str) -> (f64, f64) {
    let number = |after: &str| -> f64 {
        let at = e.find(after).expect(after) + after.len();
        e[at..].split([' ', ')']).next().unwrap().parse().unwrap()
    };
    (number("it gives "), number("\"` ("))
}

/// A posture at another value of its descriptor than the one it is written for (the legs at
/// twice alpha, or exchanged) would print Xi and eps for one alpha computed at another.
#[test]
fn a_posture_not_at_its_descriptor_is_refused() {
    let plain = compass_gait();
    for posture in [
        "posture = { theta1 = \"2*alpha\", theta2 = \"-2*alpha\" }",
        "posture = { theta1 = \"-alpha\", theta2 = \"alpha\" }",
    ] {
        let src = edited(
            &plain,
            "posture = { theta1 = \"alpha\", theta2 = \"-alpha\" }",
            posture,
        );
        let e = derives(&src).expect_err(posture);
        assert!(e.starts_with(&at_line_of(&src, "posture = {")), "{e}");
        assert!(
            e.contains("the impact posture is not at its descriptors"),
            "{e}"
        );
    }
}

/// The rimless wheel strikes at alpha = pi/8 alone; a cycle guess near it (theta = -0.39 rad,
/// not -pi/8 to nine digits) is where a search starts, and does not make the posture wrong.
#[test]
fn a_rough_guess_does_not_make_a_one_angle_posture_wrong() {
    let src = model_text("../models/rimless_wheel.toml");
    assert!(!src.contains("[cycle]"));
    let src = format!("{src}\n[cycle]\nguess = {{ theta = -0.39, theta_dot = 1.2 }}\n");
    let model = parse_model("rimless_wheel.toml", &src).unwrap_or_else(|e| panic!("{e}"));
    walker_derive::derive_equations(&model).unwrap_or_else(|e| panic!("{e}"));
}

/// A posture entry the engine cannot put into a sine (a constant phase other than a multiple of
/// pi/2, a fractional factor) is located at the posture, with what to write: the message had
/// no line.
#[test]
fn a_posture_entry_that_cannot_go_into_a_sine_is_located() {
    for bad in ["0.1 - alpha", "-alpha/2"] {
        let src = edited(
            &compass_gait(),
            "posture = { theta1 = \"alpha\", theta2 = \"-alpha\" }",
            &format!("posture = {{ theta1 = \"alpha\", theta2 = \"{bad}\" }}"),
        );
        let e = derives(&src).expect_err(bad);
        assert!(e.starts_with(&at_line_of(&src, "posture = {")), "{e}");
        assert!(
            e.contains("the posture's `theta2` cannot be put into the equations"),
            "{e}"
        );
        assert!(e.contains("`pi/2 - alpha`"), "{e}");
    }
}

/// Valid walkers the checks must not refuse: the compass gait with its contacts listed the other
/// way round (the swing foot's first: at alpha = 0 both feet are at the origin), with a second
/// descriptor the posture does not take (a step length), with a descriptor that takes only
/// positive values (|alpha|); the rimless wheel with its descriptor's unit spelled `radian`, and
/// with a second descriptor and a rough guess.
#[test]
fn valid_edits_are_not_refused() {
    let plain = compass_gait();
    let contacts = "[[contact]]\nname = \"leg1_foot\"\nat = \"leg1.foot\"\n\n[[contact]]\nname = \"leg2_foot\"\nat = \"leg2.foot\"";
    let swapped = "[[contact]]\nname = \"leg2_foot\"\nat = \"leg2.foot\"\n\n[[contact]]\nname = \"leg1_foot\"\nat = \"leg1.foot\"";
    let step = "[[descriptor]]\nname = \"step\"\nexpr = \"(a + b)*(sin(theta1) - sin(theta2))\"\nunit = \"m\"\ndoc = \"Step length.\"\n\n[impact]";
    let descriptor = "expr = \"(theta1 - theta2)/2\"";
    for (what, src) in [
        ("contacts swapped", edited(&plain, contacts, swapped)),
        ("a step length", edited(&plain, "[impact]", step)),
        (
            "|alpha|",
            edited(&plain, descriptor, "expr = \"sqrt((theta1 - theta2)^2)/2\""),
        ),
    ] {
        derives(&src).unwrap_or_else(|e| panic!("{what}: {e}"));
    }
    let wheel = model_text("../models/rimless_wheel.toml");
    let radian = edited(
        &wheel,
        "expr = \"theta\"\nunit = \"rad\"",
        "expr = \"theta\"\nunit = \"radian\"",
    );
    let hub = format!(
        "{}\n[cycle]\nguess = {{ theta = -0.39, theta_dot = 1.2 }}\n",
        edited(
            &wheel,
            "[impact]",
            "[[descriptor]]\nname = \"h\"\nexpr = \"l*cos(theta)\"\nunit = \"m\"\ndoc = \"Hub height.\"\n\n[impact]"
        )
    );
    for (what, src) in [("radian", radian), ("hub height and a guess", hub)] {
        let model =
            parse_model("rimless_wheel.toml", &src).unwrap_or_else(|e| panic!("{what}: {e}"));
        walker_derive::derive_equations(&model).unwrap_or_else(|e| panic!("{what}: {e}"));
    }
}

/// A sign slipped in front of a turned angle (crossed_frames' `theta2 = "frame1.theta - pi/2"`
/// written `"-frame1.theta - pi/2"`): the suggestion keeps the entry's quarter turn. The bare
/// angle `frame1.theta` passes this check too (the cross looks the same turned by a quarter) but
/// is another relabel: simulated, the next strike is by another spoke than the one it names
/// (docs/model-format.md).
#[test]
fn a_slipped_sign_before_a_turned_angle_keeps_the_turn_in_the_suggestion() {
    let plain = model_text("../models/crossed_frames.toml");
    let file = "crossed_frames.toml";
    let shipped = "theta2 = \"frame1.theta - pi/2\"";
    let src = edited(&plain, shipped, "theta2 = \"-frame1.theta - pi/2\"");
    let e = derives_as(file, &src).unwrap_err();
    assert_blames(&e, "theta2", "frame1.theta - pi/2");
    let mended = suggested(&src, &e);
    assert_eq!(mended, plain);
    // The turn is kept as written whatever its sign: `-frame1.theta + pi/2` gets
    // `frame1.theta + pi/2`, which passes (a half turn from the shipped entry, the same cross)
    // but is not the shipped relabel. Two slips in one entry are not undone.
    let src = edited(&plain, shipped, "theta2 = \"-frame1.theta + pi/2\"");
    let e = derives_as(file, &src).unwrap_err();
    assert_blames(&e, "theta2", "frame1.theta + pi/2");
}
