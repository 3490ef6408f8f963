//! AT length in 3D from markers and ultrasound (2.2.3, 2.2.4).
//!
//! The insertion on the calcaneus is the calcaneus marker moved along the
//! outward surface normal, back by the marker's height and the skin thickness.
//! The muscle-tendon junction (MTJ) is a point digitised in the ultrasound image
//! (in m, in the image plane), mapped by the image-to-probe calibration
//! (Prager et al. 1998) into the probe's marker frame and by the probe pose into
//! the lab. AT length is the Euclidean distance between the two.

use crate::error::{Error, Result};
use nalgebra::{Isometry3, Point2, Point3, RealField, Rotation3, Translation3, UnitQuaternion, Vector3};

/// The value as passed, in f64 for the error.
fn report<T: RealField + Copy>(v: T) -> f64 {
    v.to_subset().unwrap_or(f64::NAN)
}

fn check_point<T: RealField + Copy>(name: &'static str, p: &Point3<T>) -> Result<()> {
    match p.coords.iter().find(|c| !c.is_finite()) {
        None => Ok(()),
        Some(&c) => Err(Error::InvalidInput {
            name,
            value: report(c),
            expected: "a point with finite coordinates (the value is the first that is not)",
        }),
    }
}

fn check_scalar<T: RealField + Copy>(
    name: &'static str,
    v: T,
    expected: &'static str,
    ok: bool,
) -> Result<()> {
    if v.is_finite() && ok { Ok(()) } else { Err(Error::InvalidInput { name, value: report(v), expected }) }
}

/// `v` divided by its largest absolute component (`None` for a zero vector): a
/// direction whose norm neither overflows nor underflows (it is in [1, √3]).
fn direction<T: RealField + Copy>(v: &Vector3<T>) -> Option<Vector3<T>> {
    let largest = v.amax();
    (largest > T::zero()).then(|| v / largest)
}

/// A computed point or length: finite, or [`Error::NotRepresentable`].
fn representable<T: RealField + Copy>(quantity: &'static str, values: &[T]) -> Result<()> {
    match values.iter().find(|c| !c.is_finite()) {
        None => Ok(()),
        Some(&c) => Err(Error::NotRepresentable { quantity, value: report(c) }),
    }
}

/// The AT insertion on the calcaneus: `marker` moved by −(marker_height +
/// skin_thickness) along `outward` (the direction from the bone out through the
/// marker, e.g. from the foot's orientation relative to the shank). Lengths in m.
///
/// # Errors
/// Non-finite coordinates; a height or thickness negative or not finite; a zero `outward` vector.
pub fn calcaneus_insertion<T: RealField + Copy>(
    marker: &Point3<T>,
    outward: &Vector3<T>,
    marker_height: T,
    skin_thickness: T,
) -> Result<Point3<T>> {
    check_point("marker", marker)?;
    check_scalar("marker_height", marker_height, "finite and ≥ 0 m", marker_height >= T::zero())?;
    check_scalar("skin_thickness", skin_thickness, "finite and ≥ 0 m", skin_thickness >= T::zero())?;
    check_point("outward", &Point3::from(*outward))?;
    let Some(unit) = direction(outward).map(|d| d.normalize()) else {
        return Err(Error::InvalidInput {
            name: "outward",
            value: 0.0,
            expected: "a finite, non-zero direction",
        });
    };
    let insertion = marker - unit * (marker_height + skin_thickness);
    representable("the calcaneus insertion", insertion.coords.as_slice())?;
    Ok(insertion)
}

/// The probe's pose in the lab from its rigid three-marker triad: origin at
/// `origin`, x axis towards `on_x_axis`, z axis normal to the plane of the three
/// markers (x × (in_plane − origin)), y = z × x. Right-handed.
///
/// # Errors
/// Non-finite coordinates; coincident or collinear markers
/// ([`Error::DegenerateTriad`]).
pub fn probe_pose<T: RealField + Copy>(
    origin: &Point3<T>,
    on_x_axis: &Point3<T>,
    in_plane: &Point3<T>,
) -> Result<Isometry3<T>> {
    for (name, p) in [("origin", origin), ("on_x_axis", on_x_axis), ("in_plane", in_plane)] {
        check_point(name, p)?;
    }
    let ex = on_x_axis - origin;
    let ey = in_plane - origin;
    representable("a marker's offset from the origin", ex.as_slice())?;
    representable("a marker's offset from the origin", ey.as_slice())?;
    // Only the directions matter: each offset scaled to its largest component,
    // so that its norm neither overflows nor underflows.
    let (Some(ex), Some(ey)) = (direction(&ex), direction(&ey)) else {
        return Err(Error::DegenerateTriad { reason: "two markers coincide" });
    };
    let (lx, ly) = (ex.norm(), ey.norm());
    let normal = ex.cross(&ey);
    // |x × y| = |x||y| sin θ: collinear when sin θ is at rounding level.
    let tolerance = T::default_epsilon() * nalgebra::convert::<f64, T>(1e3);
    if normal.norm() <= tolerance * lx * ly {
        return Err(Error::DegenerateTriad { reason: "the three markers are collinear" });
    }
    let x = ex / lx;
    let z = normal.normalize();
    let y = z.cross(&x);
    let rotation = Rotation3::from_basis_unchecked(&[x, y, z]);
    Ok(Isometry3::from_parts(
        Translation3::from(origin.coords),
        UnitQuaternion::from_rotation_matrix(&rotation),
    ))
}

/// A point digitised in the ultrasound image (m, image plane z = 0) in the lab:
/// `probe_pose` ∘ `calibration` applied to (u, v, 0).
///
/// # Errors
/// Non-finite image coordinates; a point that is not finite in the lab (a
/// pose or calibration with non-finite entries, or coordinates beyond the
/// float's range: [`Error::NotRepresentable`]).
pub fn image_point_to_lab<T: RealField + Copy>(
    image_point: &Point2<T>,
    calibration: &Isometry3<T>,
    probe_pose: &Isometry3<T>,
) -> Result<Point3<T>> {
    if let Some(&c) = [image_point.x, image_point.y].iter().find(|c| !c.is_finite()) {
        return Err(Error::InvalidInput {
            name: "image_point",
            value: report(c),
            expected: "finite image coordinates (m; the value is the first that is not)",
        });
    }
    let in_image = Point3::new(image_point.x, image_point.y, T::zero());
    let in_lab = probe_pose * (calibration * in_image);
    representable("the image point in the lab", in_lab.coords.as_slice())?;
    Ok(in_lab)
}

/// AT length: the distance from the insertion to the MTJ, in m.
///
/// # Errors
/// Non-finite coordinates; a distance beyond the float's range
/// ([`Error::NotRepresentable`]).
pub fn tendon_length<T: RealField + Copy>(insertion: &Point3<T>, junction: &Point3<T>) -> Result<T> {
    check_point("insertion", insertion)?;
    check_point("junction", junction)?;
    let offset = junction - insertion;
    representable("the offset from insertion to junction", offset.as_slice())?;
    // Scaled by the largest component, so that the norm neither overflows nor underflows.
    let length = match direction(&offset) {
        Some(d) => d.norm() * offset.amax(),
        None => T::zero(),
    };
    representable("the tendon length", &[length])?;
    Ok(length)
}
