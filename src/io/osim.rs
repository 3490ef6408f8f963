//! OpenSim `.osim` models: the coordinates (which are angles) and the
//! muscles, read into the crate's parameter sets.
//!
//! Four muscle classes are read into parameters of the crate's
//! musculotendon units, every property the class has mapped, OpenSim's
//! default where the file leaves one out (OpenSim prints only the properties
//! that differ from their defaults). [`OsimMuscle::unit`] is the one way from
//! a muscle to its unit, every flag of the file applied, and
//! [`OsimModel::units`] gives a model's muscles as one collection of
//! [`OpenSimUnit`]s:
//!
//! | OpenSim class | parameters | unit |
//! |---|---|---|
//! | `DeGrooteFregly2016Muscle` | [`DeGrooteParameters`] | [`OpenSimUnit::de_groote`] |
//! | `Millard2012EquilibriumMuscle` | [`Millard2012Parameters`] (its four curves) | [`OpenSimUnit::millard2012`] |
//! | `Thelen2003Muscle` | [`Thelen2003Parameters`] | [`OpenSimUnit::thelen2003`] |
//! | `RigidTendonMuscle` | [`RigidTendonParameters`] (its three `Function`s) | [`OpenSimUnit::rigid_tendon`] |
//!
//! Any other muscle class (`Millard2012AccelerationMuscle`, the deprecated
//! Schutte and Delp muscles, …), a property the class does not have in
//! OpenSim 4.6 (a misspelling, another version's property), and a property
//! the crate's component cannot take (a De Groote muscle with fibre damping
//! or its passive force ignored, a Millard curve given only some of its
//! optional shape properties, a rigid-tendon curve of a `Function` class the
//! crate does not evaluate) is read as [`MuscleModel::Unsupported`] with the
//! reason; asking it for a unit is an [`Error::Unsupported`] naming the file,
//! the muscle, its class and the property. Forces that are not muscles are
//! skipped. Properties that do not change a unit's forces (the control
//! bounds, the path's geometry, OpenSim's initial-state guesses
//! `default_activation` and `default_fiber_length`, which a trial's start
//! replaces) are read past.

use super::format_error;
use crate::error::{Error, FormatFault, Result, UnsupportedFault};
use crate::musculotendon::{
    DeGrooteParameters, Millard2012Parameters, OpenSimFlags, OpenSimUnit, RigidTendonParameters,
    Thelen2003Parameters,
};
use crate::opensim::{MillardPassiveShape, MillardTendonShape, OpenSimFunction};
use roxmltree::Node;
use std::collections::HashMap;
use std::path::Path;

/// What kind of motion a coordinate describes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum CoordinateKind {
    /// An angle (rad; in degrees in a `.mot` written `inDegrees=yes`).
    Rotational,
    /// A translation (m).
    Translational,
    /// Neither the joint type nor the coordinate says (a joint type the reader does not know).
    Unknown,
}

/// A generalised coordinate of a model.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Coordinate {
    /// The coordinate's name (a `.mot` column label).
    pub name: String,
    /// The joint that owns it.
    pub joint: String,
    /// Its kind.
    pub kind: CoordinateKind,
}

/// A muscle's parameters, by OpenSim class.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum MuscleModel {
    /// A `DeGrooteFregly2016Muscle`.
    DeGroote(DeGrooteParameters<f64>),
    /// A `Millard2012EquilibriumMuscle`.
    Millard(Box<Millard2012Parameters<f64>>),
    /// A `Thelen2003Muscle`.
    Thelen(Thelen2003Parameters<f64>),
    /// A `RigidTendonMuscle`.
    RigidTendon(Box<RigidTendonParameters<f64>>),
    /// A class or property the crate does not model.
    Unsupported {
        /// What is not supported, and what is instead.
        fault: UnsupportedFault,
    },
}

/// A muscle of a model.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OsimMuscle {
    /// Its name (a MuscleAnalysis column label).
    pub name: String,
    /// Its OpenSim class (`Thelen2003Muscle`, …).
    pub class: String,
    /// Its parameters.
    pub model: MuscleModel,
    /// `ignore_tendon_compliance`: OpenSim treats the tendon as rigid.
    pub ignore_tendon_compliance: bool,
    /// `ignore_activation_dynamics`: OpenSim takes activation = excitation.
    pub ignore_activation_dynamics: bool,
    /// `appliesForce`: false where the muscle is switched off in the model.
    pub applies_force: bool,
    #[cfg_attr(feature = "serde", serde(default))]
    file: String,
}

impl OsimMuscle {
    fn unsupported(&self, wanted: &'static str) -> Error {
        let fault = match &self.model {
            MuscleModel::Unsupported { fault } => fault.clone(),
            _ => UnsupportedFault::NotClass { class: self.class.as_str().into(), wanted: wanted.into() },
        };
        Error::Unsupported {
            file: self.file.clone(),
            item: format!("muscle `{}` ({})", self.name, self.class),
            fault,
        }
    }

    /// Whether the crate models this muscle: `Err` with the reason where not.
    ///
    /// # Errors
    /// [`Error::Unsupported`] naming the file, muscle, class and property.
    pub fn supported(&self) -> Result<()> {
        match self.model {
            MuscleModel::Unsupported { .. } => Err(self.unsupported("supported class")),
            _ => Ok(()),
        }
    }

    /// Its parameters, where it is a `DeGrooteFregly2016Muscle` the crate models.
    ///
    /// # Errors
    /// [`Error::Unsupported`] for another class or an unsupported property.
    pub fn de_groote(&self) -> Result<&DeGrooteParameters<f64>> {
        match &self.model {
            MuscleModel::DeGroote(p) => Ok(p),
            _ => Err(self.unsupported("DeGrooteFregly2016Muscle")),
        }
    }

    /// Its parameters, where it is a `Millard2012EquilibriumMuscle` the crate models.
    ///
    /// # Errors
    /// As [`de_groote`](Self::de_groote).
    pub fn millard(&self) -> Result<&Millard2012Parameters<f64>> {
        match &self.model {
            MuscleModel::Millard(p) => Ok(p),
            _ => Err(self.unsupported("Millard2012EquilibriumMuscle")),
        }
    }

    /// Its parameters, where it is a `Thelen2003Muscle` the crate models.
    ///
    /// # Errors
    /// As [`de_groote`](Self::de_groote).
    pub fn thelen(&self) -> Result<&Thelen2003Parameters<f64>> {
        match &self.model {
            MuscleModel::Thelen(p) => Ok(p),
            _ => Err(self.unsupported("Thelen2003Muscle")),
        }
    }

    /// Its parameters, where it is a `RigidTendonMuscle` the crate models.
    ///
    /// # Errors
    /// As [`de_groote`](Self::de_groote).
    pub fn rigid_tendon(&self) -> Result<&RigidTendonParameters<f64>> {
        match &self.model {
            MuscleModel::RigidTendon(p) => Ok(p),
            _ => Err(self.unsupported("RigidTendonMuscle")),
        }
    }

    /// The flags of the file (`ignore_tendon_compliance`, `ignore_activation_dynamics`).
    pub fn flags(&self) -> OpenSimFlags {
        OpenSimFlags {
            ignore_tendon_compliance: self.ignore_tendon_compliance,
            ignore_activation_dynamics: self.ignore_activation_dynamics,
        }
    }

    /// The muscle as a unit, every property and flag of the file applied:
    /// the one way from an `.osim` muscle to a unit (the per-class parameter
    /// accessors above leave the flags to the caller).
    ///
    /// # Errors
    /// [`Error::Unsupported`] naming the file, the muscle, its class and the
    /// property where the crate does not model it (a class, a property it
    /// does not know, a value it cannot take, a flag OpenSim itself refuses
    /// for the class); a parameter outside its component's domain.
    pub fn unit(&self) -> Result<OpenSimUnit<f64>> {
        let flags = self.flags();
        let unit = match &self.model {
            MuscleModel::DeGroote(p) => OpenSimUnit::de_groote(p, flags),
            MuscleModel::Millard(p) => OpenSimUnit::millard2012(p, flags),
            MuscleModel::Thelen(p) => OpenSimUnit::thelen2003(p, flags),
            MuscleModel::RigidTendon(p) => OpenSimUnit::rigid_tendon((**p).clone()),
            MuscleModel::Unsupported { .. } => return Err(self.unsupported("supported class")),
        };
        unit.map_err(|e| match e {
            Error::Unsupported { fault, .. } => Error::Unsupported {
                file: self.file.clone(),
                item: format!("muscle `{}` ({})", self.name, self.class),
                fault,
            },
            other => other,
        })
    }
}

/// An OpenSim model's coordinates and muscles.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct OsimModel {
    /// The model's name.
    pub name: String,
    /// Its coordinates, in file order.
    pub coordinates: Vec<Coordinate>,
    /// Its muscles (supported or not), in file order.
    pub muscles: Vec<OsimMuscle>,
    #[cfg_attr(feature = "serde", serde(default))]
    file: String,
}

impl OsimModel {
    /// Every muscle that applies force (`appliesForce`, as OpenSim's model
    /// leaves the others out of its forces), by name and as its unit
    /// ([`OsimMuscle::unit`]), in file order.
    ///
    /// # Errors
    /// The first such muscle's error of [`OsimMuscle::unit`] (filter by
    /// [`OsimMuscle::supported`] and build each with `unit` to skip those the
    /// crate does not model).
    pub fn units(&self) -> Result<Vec<(String, OpenSimUnit<f64>)>> {
        self.muscles.iter().filter(|m| m.applies_force).map(|m| Ok((m.name.clone(), m.unit()?))).collect()
    }

    /// The muscle `name`.
    ///
    /// # Errors
    /// [`Error::Channel`] where the model has none of that name (the error lists those it has).
    pub fn muscle(&self, name: &str) -> Result<&OsimMuscle> {
        self.muscles.iter().find(|m| m.name == name).ok_or_else(|| Error::Channel {
            channel: name.to_owned(),
            fault: crate::error::ChannelFault::Missing {
                kind: "muscle",
                available: self.muscles.iter().map(|m| m.name.clone()).collect(),
            },
        })
    }
}

/// Reads the `.osim` model at `path`.
///
/// # Errors
/// [`Error::Io`] where the file cannot be read; [`Error::Format`] naming the
/// line: XML that does not parse, no `Model` element, a muscle property that
/// is not a number (or `true`/`false`).
///
/// # Example
/// ```
/// let model = musculotendon::io::read_osim(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/io/leg.osim"))?;
/// let soleus = model.muscle("sol")?.thelen()?;
/// assert_eq!(soleus.max_isometric_force, 3500.0);
/// let unit = model.muscle("sol")?.unit()?; // every flag of the file applied
/// assert_eq!(unit.class_name(), "Thelen2003Muscle");
/// assert_eq!(model.muscle("ta")?.unit()?.class_name(), "RigidTendonMuscle");
/// # Ok::<(), musculotendon::Error>(())
/// ```
pub fn read_osim(path: impl AsRef<Path>) -> Result<OsimModel> {
    let path = path.as_ref();
    let text = super::read_text(path)?;
    parse_osim(&path.display().to_string(), &text)
}

/// Parses the text of a `.osim` file (`file` names it in errors); as [`read_osim`].
///
/// # Errors
/// As [`read_osim`].
pub fn parse_osim(file: &str, text: &str) -> Result<OsimModel> {
    let options = roxmltree::ParsingOptions { allow_dtd: false, nodes_limit: 1 << 24, ..Default::default() };
    let doc = roxmltree::Document::parse_with_options(text, options).map_err(|e| {
        format_error(file, Some(e.pos().row as usize), FormatFault::NotXml { message: e.to_string() })
    })?;
    let model = doc
        .descendants()
        .find(|n| n.has_tag_name("Model"))
        .ok_or_else(|| format_error(file, None, FormatFault::Missing { part: "a <Model> element".into() }))?;
    let line = |n: Node<'_, '_>| doc.text_pos_at(n.range().start).row as usize;
    let ctx = Context { file, line: &line };
    let mut coordinates = Vec::new();
    // The joints are the elements of the JointSet's `objects` (as OpenSim lists
    // them): each node is visited once, however deeply a file nests elements.
    for set in model.children().filter(|n| n.has_tag_name("JointSet")) {
        for joint in set
            .children()
            .filter(|n| n.is_element() && n.has_tag_name("objects"))
            .flat_map(|o| o.children().filter(Node::is_element))
        {
            coordinates.extend(joint_coordinates(joint));
        }
    }
    let mut muscles = Vec::new();
    for set in model.children().filter(|n| n.has_tag_name("ForceSet")) {
        for objects in set.children().filter(|n| n.has_tag_name("objects")) {
            for force in
                objects.children().filter(|n| n.is_element() && n.tag_name().name().contains("Muscle"))
            {
                muscles.push(ctx.muscle(force)?);
            }
        }
    }
    Ok(OsimModel {
        name: model.attribute("name").unwrap_or("").to_owned(),
        coordinates,
        muscles,
        file: file.to_owned(),
    })
}

/// The coordinates of `joint` and their kinds (from the joint type; a
/// CustomJoint's spatial transform; an OpenSim 3 `motion_type`).
fn joint_coordinates(joint: Node<'_, '_>) -> Vec<Coordinate> {
    let joint_name = joint.attribute("name").unwrap_or("").to_owned();
    let names: Vec<(String, Option<CoordinateKind>)> = joint
        .descendants()
        .filter(|n| n.has_tag_name("Coordinate"))
        .map(|c| {
            let motion = child_text(c, "motion_type").map(|t| match t.trim() {
                "rotational" => CoordinateKind::Rotational,
                "translational" => CoordinateKind::Translational,
                _ => CoordinateKind::Unknown,
            });
            (c.attribute("name").unwrap_or("").to_owned(), motion)
        })
        .collect();
    let class = joint.tag_name().name();
    // A CustomJoint's transform axes by their first coordinate (the first axis of each), found once.
    let mut axes: HashMap<&str, &str> = HashMap::new();
    if class == "CustomJoint" {
        for axis in joint.descendants().filter(|n| n.has_tag_name("TransformAxis")) {
            if let (Some(first), Some(axis_name)) = (
                child_text(axis, "coordinates").and_then(|c| c.split_whitespace().next()),
                axis.attribute("name"),
            ) {
                axes.entry(first).or_insert(axis_name);
            }
        }
    }
    let by_type = |i: usize| -> CoordinateKind {
        use CoordinateKind::{Rotational, Translational, Unknown};
        match class {
            "PinJoint" | "UniversalJoint" | "BallJoint" | "GimbalJoint" | "EllipsoidJoint" => Rotational,
            "SliderJoint" => Translational,
            "PlanarJoint" => [Rotational, Translational, Translational][i.min(2)],
            "FreeJoint" => {
                if i < 3 {
                    Rotational
                } else {
                    Translational
                }
            }
            "CustomJoint" => match axes.get(names[i].0.as_str()).copied() {
                Some(a) if a.starts_with("rotation") => Rotational,
                Some(a) if a.starts_with("translation") => Translational,
                _ => Unknown,
            },
            _ => Unknown,
        }
    };
    names
        .iter()
        .enumerate()
        .map(|(i, (name, motion))| Coordinate {
            name: name.clone(),
            joint: joint_name.clone(),
            kind: motion.unwrap_or_else(|| by_type(i)),
        })
        .collect()
}

fn child_text<'a>(node: Node<'a, '_>, tag: &str) -> Option<&'a str> {
    node.children().find(|n| n.has_tag_name(tag)).and_then(|n| n.text())
}

/// Each listed field of `$target` read from the property of its own name (or
/// the name given) of node `$node`, its present value (OpenSim's default,
/// set by the parameters' `new`) where the file leaves the property out.
macro_rules! overwrite {
    ($ctx:expr, $node:expr, $target:expr, { $($field:ident $(= $tag:literal)?),* $(,)? }) => {
        $( $target.$field = $ctx.number($node, overwrite!(@tag $field $($tag)?), $target.$field)?; )*
    };
    (@tag $field:ident $tag:literal) => { $tag };
    (@tag $field:ident) => { stringify!($field) };
}

struct Context<'a> {
    file: &'a str,
    line: &'a dyn Fn(Node<'_, '_>) -> usize,
}

impl Context<'_> {
    /// Property `tag` of `node` as a number, `default` where absent.
    fn number(&self, node: Node<'_, '_>, tag: &str, default: f64) -> Result<f64> {
        Ok(self.optional(node, tag)?.unwrap_or(default))
    }

    /// Property `tag` of `node` as a number; `None` where absent or empty (OpenSim
    /// prints an optional property it holds no value of as an empty element:
    /// `<stiffness_at_one_norm_force></stiffness_at_one_norm_force>`).
    fn optional(&self, node: Node<'_, '_>, tag: &str) -> Result<Option<f64>> {
        let Some(child) = node.children().find(|n| n.has_tag_name(tag)) else { return Ok(None) };
        let text = child.text().unwrap_or("").trim();
        if text.is_empty() {
            return Ok(None);
        }
        text.parse::<f64>().map(Some).map_err(|_| {
            let fault = FormatFault::NotANumber { field: format!("<{tag}>"), text: text.to_owned() };
            format_error(self.file, Some((self.line)(child)), fault)
        })
    }

    fn flag(&self, node: Node<'_, '_>, tag: &str, default: bool) -> Result<bool> {
        let Some(child) = node.children().find(|n| n.has_tag_name(tag)) else { return Ok(default) };
        match child.text().unwrap_or("").trim() {
            "true" => Ok(true),
            "false" => Ok(false),
            t => Err(format_error(
                self.file,
                Some((self.line)(child)),
                FormatFault::Invalid {
                    field: format!("<{tag}>"),
                    value: t.to_owned(),
                    expected: "must be true or false",
                },
            )),
        }
    }

    fn muscle(&self, node: Node<'_, '_>) -> Result<OsimMuscle> {
        let class = node.tag_name().name().to_owned();
        let model = match class.as_str() {
            "DeGrooteFregly2016Muscle" => self.de_groote(node)?,
            "Millard2012EquilibriumMuscle" => self.millard(node)?,
            "Thelen2003Muscle" => self.thelen(node)?,
            "RigidTendonMuscle" => self.rigid_tendon(node)?,
            _ => MuscleModel::Unsupported {
                fault: UnsupportedFault::Class { supported: MUSCLE_CLASSES.map(Box::from).into() },
            },
        };
        let model = match (&model, unknown_property(node, &class)) {
            (MuscleModel::Unsupported { .. }, _) | (_, None) => model,
            (_, Some((property, value))) => unsupported_property(
                &property,
                &value,
                "the crate does not know this property of the class, so cannot apply it",
            ),
        };
        Ok(OsimMuscle {
            name: node.attribute("name").unwrap_or("").to_owned(),
            class,
            model,
            ignore_tendon_compliance: self.flag(node, "ignore_tendon_compliance", false)?,
            ignore_activation_dynamics: self.flag(node, "ignore_activation_dynamics", false)?,
            applies_force: self.flag(node, "appliesForce", true)?,
            file: self.file.to_owned(),
        })
    }

    /// F_max, l_opt and l_s of muscle `n`, OpenSim's `Muscle` defaults where absent.
    fn sizes(&self, n: Node<'_, '_>) -> Result<(f64, f64, f64)> {
        Ok((
            self.number(n, "max_isometric_force", 1000.0)?,
            self.number(n, "optimal_fiber_length", 0.1)?,
            self.number(n, "tendon_slack_length", 0.2)?,
        ))
    }

    fn de_groote(&self, n: Node<'_, '_>) -> Result<MuscleModel> {
        let (f_max, l_opt, l_s) = self.sizes(n)?;
        let mut p = DeGrooteParameters::new(f_max, l_opt, l_s);
        overwrite!(self, n, p, {
            pennation_angle_at_optimal,
            max_contraction_velocity,
            tendon_strain_at_one_norm_force,
            passive_fiber_strain_at_one_norm_force,
            active_force_width_scale,
            activation_time_constant,
            deactivation_time_constant,
            activation_dynamics_smoothing,
        });
        if self.number(n, "fiber_damping", 0.0)? != 0.0 {
            return Ok(unsupported_property(
                "fiber_damping",
                "not 0",
                "the crate's De Groote unit has no fibre damping",
            ));
        }
        if self.number(n, "optimal_force", 1.0)? != 1.0 {
            return Ok(unsupported_property(
                "optimal_force",
                "not 1",
                "OpenSim's DeGrooteFregly2016Muscle refuses it too",
            ));
        }
        if self.flag(n, "ignore_passive_fiber_force", false)? {
            return Ok(unsupported_property(
                "ignore_passive_fiber_force",
                "true",
                "the crate's De Groote unit always has it",
            ));
        }
        Ok(MuscleModel::DeGroote(p))
    }

    fn thelen(&self, n: Node<'_, '_>) -> Result<MuscleModel> {
        let (f_max, l_opt, l_s) = self.sizes(n)?;
        let mut p = Thelen2003Parameters::new(f_max, l_opt, l_s);
        overwrite!(self, n, p, {
            pennation_angle_at_optimal,
            max_contraction_velocity,
            fmax_tendon_strain = "FmaxTendonStrain",
            fmax_muscle_strain = "FmaxMuscleStrain",
            kshape_active = "KshapeActive",
            kshape_passive = "KshapePassive",
            af = "Af",
            flen = "Flen",
            fv_linear_extrap_threshold,
            activation_time_constant,
            deactivation_time_constant,
            minimum_activation,
            maximum_pennation_angle,
        });
        Ok(MuscleModel::Thelen(p))
    }

    fn rigid_tendon(&self, n: Node<'_, '_>) -> Result<MuscleModel> {
        let (f_max, l_opt, l_s) = self.sizes(n)?;
        let mut p = RigidTendonParameters::new(f_max, l_opt, l_s);
        overwrite!(self, n, p, { pennation_angle_at_optimal, max_contraction_velocity });
        for (tag, curve) in [
            ("active_force_length_curve", &mut p.active_force_length_curve),
            ("passive_force_length_curve", &mut p.passive_force_length_curve),
            ("force_velocity_curve", &mut p.force_velocity_curve),
        ] {
            let Some(property) = n.children().find(|c| c.has_tag_name(tag)) else { continue };
            match self.function(property)? {
                Some(f) => *curve = f,
                None => {
                    let class = property.children().find(Node::is_element).map(|f| f.tag_name().name());
                    return Ok(unsupported_property(
                        tag,
                        class.unwrap_or("empty"),
                        "the crate reads SimmSpline (NaturalCubicSpline), PiecewiseLinearFunction and Constant",
                    ));
                }
            }
        }
        Ok(MuscleModel::RigidTendon(Box::new(p)))
    }

    /// The `Function` inside property element `property`, where the crate
    /// evaluates its class (`None` where not); knots that are not numbers, of
    /// unequal counts or not increasing are a format error naming the line.
    fn function(&self, property: Node<'_, '_>) -> Result<Option<OpenSimFunction<f64>>> {
        let Some(f) = property.children().find(Node::is_element) else { return Ok(None) };
        let line = (self.line)(f);
        let invalid = |field: &str, message: String| {
            let fault = FormatFault::Invalid {
                field: field.to_owned(),
                value: message,
                expected: "knots OpenSim can evaluate (as many x as y, at least two, x increasing)",
            };
            format_error(self.file, Some(line), fault)
        };
        let numbers = |tag: &str| -> Result<Vec<f64>> {
            let text = child_text(f, tag).unwrap_or("");
            text.split_whitespace()
                .map(|t| {
                    t.parse::<f64>().map_err(|_| {
                        let fault = FormatFault::NotANumber { field: format!("<{tag}>"), text: t.to_owned() };
                        format_error(self.file, Some(line), fault)
                    })
                })
                .collect()
        };
        let built = match f.tag_name().name() {
            "SimmSpline" | "NaturalCubicSpline" | "natCubicSpline" => {
                OpenSimFunction::simm_spline(numbers("x")?, numbers("y")?)
            }
            "PiecewiseLinearFunction" => OpenSimFunction::piecewise_linear(numbers("x")?, numbers("y")?),
            "Constant" => OpenSimFunction::constant(self.number(f, "value", 0.0)?),
            _ => return Ok(None),
        };
        built.map(Some).map_err(|e| invalid(f.tag_name().name(), e.to_string()))
    }

    fn millard(&self, n: Node<'_, '_>) -> Result<MuscleModel> {
        let (f_max, l_opt, l_s) = self.sizes(n)?;
        let mut p = Millard2012Parameters::new(f_max, l_opt, l_s);
        overwrite!(self, n, p, {
            pennation_angle_at_optimal,
            max_contraction_velocity,
            fiber_damping,
            minimum_activation,
            activation_time_constant,
            deactivation_time_constant,
            maximum_pennation_angle,
        });
        let curve = |tag: &str| n.children().find(|c| c.has_tag_name(tag));
        if let Some(c) = curve("ActiveForceLengthCurve") {
            overwrite!(self, c, p.active_force_length, {
                min_norm_active_fiber_length,
                transition_norm_fiber_length,
                max_norm_active_fiber_length,
                shallow_ascending_slope,
                minimum_value,
            });
        }
        if let Some(c) = curve("ForceVelocityCurve") {
            overwrite!(self, c, p.force_velocity, {
                concentric_slope_at_vmax,
                concentric_slope_near_vmax,
                isometric_slope,
                eccentric_slope_at_vmax,
                eccentric_slope_near_vmax,
                max_eccentric_velocity_force_multiplier,
                concentric_curviness,
                eccentric_curviness,
            });
        }
        if let Some(c) = curve("FiberForceLengthCurve") {
            overwrite!(self, c, p.fiber_force_length, { strain_at_zero_force, strain_at_one_norm_force });
            let f = &mut p.fiber_force_length;
            let shape = [
                self.optional(c, "stiffness_at_low_force")?,
                self.optional(c, "stiffness_at_one_norm_force")?,
                self.optional(c, "curviness")?,
            ];
            f.shape = match shape {
                [Some(stiffness_at_low_force), Some(stiffness_at_one_norm_force), Some(curviness)] => {
                    Some(MillardPassiveShape {
                        stiffness_at_low_force,
                        stiffness_at_one_norm_force,
                        curviness,
                    })
                }
                [None, None, None] => None,
                _ => {
                    return Ok(partial_shape(
                        "FiberForceLengthCurve",
                        ["stiffness_at_low_force", "stiffness_at_one_norm_force", "curviness"],
                    ));
                }
            };
        }
        if let Some(c) = curve("TendonForceLengthCurve") {
            overwrite!(self, c, p.tendon_force_length, { strain_at_one_norm_force });
            let t = &mut p.tendon_force_length;
            let shape = [
                self.optional(c, "stiffness_at_one_norm_force")?,
                self.optional(c, "norm_force_at_toe_end")?,
                self.optional(c, "curviness")?,
            ];
            t.shape = match shape {
                [Some(stiffness_at_one_norm_force), Some(norm_force_at_toe_end), Some(curviness)] => {
                    Some(MillardTendonShape { stiffness_at_one_norm_force, norm_force_at_toe_end, curviness })
                }
                [None, None, None] => None,
                _ => {
                    return Ok(partial_shape(
                        "TendonForceLengthCurve",
                        ["stiffness_at_one_norm_force", "norm_force_at_toe_end", "curviness"],
                    ));
                }
            };
        }
        Ok(MuscleModel::Millard(Box::new(p)))
    }
}

/// Every property a muscle class has in OpenSim 4.6 (those of `Muscle`,
/// `PathActuator`, `Actuator` and `Force` first), which the reader applies or
/// knows not to change the unit's forces (control bounds, the path's geometry,
/// the initial-state guesses a trial's start replaces).
const COMMON_PROPERTIES: [&str; 15] = [
    "min_control",
    "max_control",
    "GeometryPath",
    "optimal_force",
    "appliesForce",
    "isDisabled",
    "components",
    "max_isometric_force",
    "optimal_fiber_length",
    "tendon_slack_length",
    "pennation_angle_at_optimal",
    "max_contraction_velocity",
    "ignore_tendon_compliance",
    "ignore_activation_dynamics",
    "default_activation",
];

/// Each class's own properties, beside [`COMMON_PROPERTIES`].
fn class_properties(class: &str) -> &'static [&'static str] {
    match class {
        "DeGrooteFregly2016Muscle" => &[
            "activation_time_constant",
            "deactivation_time_constant",
            "default_normalized_tendon_force",
            "active_force_width_scale",
            "fiber_damping",
            "passive_fiber_strain_at_one_norm_force",
            "tendon_strain_at_one_norm_force",
            "ignore_passive_fiber_force",
            "tendon_compliance_dynamics_mode",
            "activation_dynamics_smoothing",
        ],
        "Millard2012EquilibriumMuscle" => &[
            "default_fiber_length",
            "activation_time_constant",
            "deactivation_time_constant",
            "minimum_activation",
            "maximum_pennation_angle",
            "fiber_damping",
            "ActiveForceLengthCurve",
            "ForceVelocityCurve",
            "FiberForceLengthCurve",
            "TendonForceLengthCurve",
        ],
        "Thelen2003Muscle" => &[
            "default_fiber_length",
            "activation_time_constant",
            "deactivation_time_constant",
            "FmaxTendonStrain",
            "FmaxMuscleStrain",
            "KshapeActive",
            "KshapePassive",
            "Af",
            "Flen",
            "fv_linear_extrap_threshold",
            "maximum_pennation_angle",
            "minimum_activation",
        ],
        "RigidTendonMuscle" => {
            &["active_force_length_curve", "passive_force_length_curve", "force_velocity_curve"]
        }
        _ => &[],
    }
}

/// The first property of muscle `node` that its class does not have in
/// OpenSim 4.6 (a misspelling, another version's property): its name and
/// text. Never skipped silently.
fn unknown_property(node: Node<'_, '_>, class: &str) -> Option<(String, String)> {
    let own = class_properties(class);
    node.children().filter(Node::is_element).find_map(|c| {
        let tag = c.tag_name().name();
        (!COMMON_PROPERTIES.contains(&tag) && !own.contains(&tag)).then(|| {
            let text = c.text().unwrap_or("").trim();
            let value = if text.is_empty() { "given".to_owned() } else { text.chars().take(40).collect() };
            (tag.to_owned(), value)
        })
    })
}

/// A property the crate's component cannot take: its name, its value in words, why.
fn unsupported_property(property: &str, value: &str, why: &str) -> MuscleModel {
    let fault =
        UnsupportedFault::Property { property: property.into(), value: value.into(), why: why.into() };
    MuscleModel::Unsupported { fault }
}

/// Some but not all of a curve's three shape properties.
fn partial_shape(curve: &str, properties: [&str; 3]) -> MuscleModel {
    let fault =
        UnsupportedFault::PartialShape { curve: curve.into(), properties: properties.map(Box::from).into() };
    MuscleModel::Unsupported { fault }
}

/// The muscle classes the crate reads.
const MUSCLE_CLASSES: [&str; 4] =
    ["DeGrooteFregly2016Muscle", "Millard2012EquilibriumMuscle", "Thelen2003Muscle", "RigidTendonMuscle"];
