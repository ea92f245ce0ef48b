//! Every form of one rotation: the 24 Euler conventions as SciPy names them,
//! gimbal lock, and the rotation block of a matrix read as an axis and angle,
//! a quaternion and Euler angles at once (what `rotation()` reports and the
//! "Rotation as …" panel shows).
//!
//! A convention's name is three axis letters, upper case for intrinsic (about
//! the moving axes: `"XYZ"` is `M = Rx(a) Ry(b) Rz(c)`) and lower case for
//! extrinsic (about the fixed axes, in time order: `"xyz"` is
//! `M = Rz(c) Ry(b) Rx(a)`), as `scipy.spatial.transform.Rotation` writes them.

use glam::{DMat3, DMat4, DQuat, DVec3};

use crate::convert::{
    self, Axis, EulerFrame, EulerOrder, ROTATION_TOL, euler_to_matrix, matrix_to_axis_angle,
    matrix_to_euler, matrix_to_quat,
};

/// How close to its singularity an Euler decomposition counts as gimbal
/// locked, in degrees: the Tait–Bryan middle angle within this of ±90°, the
/// proper Euler middle angle within this of 0° or 180°.
pub const GIMBAL_LOCK_TOL_DEG: f64 = 0.5;

/// One of the 24 Euler conventions: an order of axes and whether the turns
/// are about the moving axes (intrinsic) or the fixed ones (extrinsic).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct EulerConvention {
    /// The axes, in the order the angles are given.
    pub order: EulerOrder,
    /// Moving (intrinsic) or fixed (extrinsic) axes.
    pub frame: EulerFrame,
}

impl Default for EulerConvention {
    /// `"ZYX"`: yaw, pitch, roll, as aerospace and robotics use it.
    fn default() -> Self {
        Self {
            order: EulerOrder(Axis::Z, Axis::Y, Axis::X),
            frame: EulerFrame::Intrinsic,
        }
    }
}

impl EulerConvention {
    /// All 24: the 12 intrinsic (6 Tait–Bryan, 6 proper Euler), then the 12 extrinsic.
    pub fn all() -> [EulerConvention; 24] {
        std::array::from_fn(|k| EulerConvention {
            order: EulerOrder::ALL[k % 12],
            frame: if k < 12 {
                EulerFrame::Intrinsic
            } else {
                EulerFrame::Extrinsic
            },
        })
    }

    /// The SciPy name: `"ZYX"` (intrinsic) or `"zyx"` (extrinsic).
    pub fn name(self) -> String {
        let upper = self.order.name();
        match self.frame {
            EulerFrame::Intrinsic => upper,
            EulerFrame::Extrinsic => upper.to_lowercase(),
        }
    }

    /// Parses a SciPy name: three letters of x, y, z, all upper case
    /// (intrinsic) or all lower case (extrinsic), no axis twice in a row.
    ///
    /// ```
    /// use mat4lab_core::rotation::EulerConvention;
    /// assert_eq!(EulerConvention::parse("zyx").unwrap().name(), "zyx");
    /// assert!(EulerConvention::parse("XXY").unwrap_err().contains("twice in a row"));
    /// assert!(EulerConvention::parse("XYZZ").is_err());
    /// assert!(EulerConvention::parse("Xyz").unwrap_err().contains("upper case"));
    /// ```
    pub fn parse(name: &str) -> Result<Self, String> {
        let text = name.trim();
        let expected = "three axis letters, upper case for intrinsic (\"ZYX\") or lower case \
                        for extrinsic (\"xyz\")";
        let letters: Vec<char> = text.chars().collect();
        if letters.len() != 3 || !letters.iter().all(|c| "xyzXYZ".contains(*c)) {
            return Err(format!(
                "\"{}\" is not an Euler order; expected {expected}",
                crate::options::short(text, 40)
            ));
        }
        let frame = if letters.iter().all(char::is_ascii_uppercase) {
            EulerFrame::Intrinsic
        } else if letters.iter().all(char::is_ascii_lowercase) {
            EulerFrame::Extrinsic
        } else {
            return Err(format!(
                "\"{text}\" mixes cases; write all three letters upper case (intrinsic, about \
                 the moving axes) or all lower case (extrinsic, about the fixed axes)"
            ));
        };
        let order = EulerOrder::from_name(text).ok_or_else(|| {
            format!(
                "\"{text}\" turns about one axis twice in a row, which is one turn; expected \
                 a Tait–Bryan order (XYZ, XZY, YXZ, YZX, ZXY, ZYX) or a proper Euler order \
                 (XYX, XZX, YXY, YZY, ZXZ, ZYZ), in either case"
            )
        })?;
        Ok(Self { order, frame })
    }

    /// Whether the first and last axes are the same (`"ZXZ"`): a proper Euler
    /// order; otherwise Tait–Bryan (`"ZYX"`).
    pub fn is_proper(self) -> bool {
        self.order.0 == self.order.2
    }

    /// The axes from the outer ring of a gimbal to the inner one, with the
    /// index of each one's angle: the given order for intrinsic, reversed for
    /// extrinsic (whose first turn, about a fixed axis, is innermost).
    pub fn nesting(self) -> [(Axis, usize); 3] {
        let EulerOrder(a, b, c) = self.order;
        match self.frame {
            EulerFrame::Intrinsic => [(a, 0), (b, 1), (c, 2)],
            EulerFrame::Extrinsic => [(c, 2), (b, 1), (a, 0)],
        }
    }

    /// The rotation of `angles_rad` in this convention, or why not (a
    /// non-finite angle).
    pub fn to_matrix(self, angles_rad: [f64; 3]) -> Result<DMat3, convert::ConvertError> {
        euler_to_matrix(self.order, self.frame, angles_rad)
    }

    /// The angles of a rotation in this convention; [`Self::to_matrix`] gives it back.
    pub fn angles(self, m: &DMat3) -> Result<[f64; 3], convert::ConvertError> {
        matrix_to_euler(m, self.order, self.frame)
    }

    /// Whether angles with this middle angle are at the singularity, within
    /// [`GIMBAL_LOCK_TOL_DEG`]: `|cos b|` (Tait–Bryan) or `|sin b|` (proper)
    /// at most `sin 0.5°`, which holds for any multiple of the turn too.
    pub fn is_locked(self, middle_rad: f64) -> bool {
        let limit = GIMBAL_LOCK_TOL_DEG.to_radians().sin();
        let measure = if self.is_proper() {
            middle_rad.sin().abs()
        } else {
            middle_rad.cos().abs()
        };
        measure <= limit
    }

    /// What the convention means, in one line, with its product.
    pub fn describe(self) -> String {
        let EulerOrder(a, b, c) = self.order;
        let (la, lb, lc) = (a.letter(), b.letter(), c.letter());
        match self.frame {
            EulerFrame::Intrinsic => format!(
                "intrinsic: about {la}, then the new {lb}, then the newer {lc}; M = R{la}(a) R{lb}(b) R{lc}(c)"
            ),
            EulerFrame::Extrinsic => format!(
                "extrinsic: about the fixed {la}, then the fixed {lb}, then the fixed {lc}; M = R{lc}(c) R{lb}(b) R{la}(a)"
            ),
        }
    }
}

/// Why a matrix's 3 × 3 block is not a rotation, in the words a student
/// needs: what it does instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum NotRotation {
    /// An entry is infinite or NaN.
    #[error("the matrix has an entry that is not a finite number")]
    NotFinite,
    /// `det = 0`: it flattens space.
    #[error(
        "det = {det:.4}: the block flattens space onto a plane or a line, which no rotation does"
    )]
    Singular {
        /// The determinant.
        det: f64,
    },
    /// `det < 0`: it mirrors.
    #[error("det = {det:.4} is negative: the block mirrors space (a rotation has det = 1)")]
    Mirror {
        /// The determinant.
        det: f64,
    },
    /// A column's length is not 1.
    #[error(
        "the columns have lengths {:.4}, {:.4}, {:.4}: the block scales (a rotation keeps every length)",
        lengths[0], lengths[1], lengths[2]
    )]
    Scale {
        /// The lengths of the three columns.
        lengths: [f64; 3],
    },
    /// Two columns are not at right angles.
    #[error(
        "columns {} and {} are at {angle_deg:.2}°, not 90°: the block shears (a rotation keeps right angles)",
        pair.0 + 1, pair.1 + 1
    )]
    Shear {
        /// The two columns (0-based).
        pair: (usize, usize),
        /// The angle between them, degrees.
        angle_deg: f64,
    },
}

/// A rotation in every form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RotationForms {
    /// The unit axis (`z` for the identity).
    pub axis: DVec3,
    /// The angle in `[0, π]`, radians.
    pub angle_rad: f64,
    /// The unit quaternion with `w ≥ 0`.
    pub quaternion: DQuat,
    /// The convention of [`RotationForms::euler_rad`].
    pub convention: EulerConvention,
    /// The Euler angles in that convention, radians, in the order of its name.
    pub euler_rad: [f64; 3],
    /// Whether that decomposition is at its singularity (see [`EulerConvention::is_locked`]).
    pub gimbal_lock: bool,
    /// How far each form rebuilds the block: the largest entry-wise
    /// difference over the axis-angle, quaternion and Euler rebuilds.
    pub round_trip_residual: f64,
}

impl RotationForms {
    /// The forms as `rotation()` reports them: `{ axis, angle, quaternion:
    /// [w, x, y, z], euler: { order, angles }, gimbal_lock }`, radians.
    pub fn to_json(&self) -> serde_json::Value {
        let q = self.quaternion;
        serde_json::json!({
            "axis": self.axis.to_array(),
            "angle": self.angle_rad,
            "quaternion": [q.w, q.x, q.y, q.z],
            "euler": { "order": self.convention.name(), "angles": self.euler_rad },
            "gimbal_lock": self.gimbal_lock,
        })
    }
}

/// The rotation block (upper-left 3 × 3) of `m` in every form, with the Euler
/// angles in `convention`; or what the block does instead of rotating.
///
/// ```
/// use mat4lab_core::rotation::{rotation_forms, EulerConvention, NotRotation};
/// use mat4lab_core::{assert_approx_eq, DMat4, DVec3};
/// let m = DMat4::from_rotation_z(0.5);
/// let r = rotation_forms(&m, EulerConvention::default()).unwrap();
/// assert_approx_eq!(r.angle_rad, 0.5);
/// assert_approx_eq!(r.euler_rad, [0.5, 0.0, 0.0]);
/// let scaled = DMat4::from_scale(DVec3::splat(2.0));
/// assert!(matches!(rotation_forms(&scaled, EulerConvention::default()), Err(NotRotation::Scale { .. })));
/// ```
pub fn rotation_forms(
    m: &DMat4,
    convention: EulerConvention,
) -> Result<RotationForms, NotRotation> {
    let block = DMat3::from_mat4(*m);
    why_not_rotation(&block)?;
    let not_rotation = |_| NotRotation::NotFinite;
    let aa = matrix_to_axis_angle(&block).map_err(not_rotation)?;
    let quaternion = matrix_to_quat(&block).map_err(not_rotation)?;
    let euler_rad = convention.angles(&block).map_err(not_rotation)?;
    let rebuilt = [
        convert::axis_angle_to_matrix(aa.axis, aa.angle_rad).map_err(not_rotation)?,
        convert::quat_to_matrix(quaternion).map_err(not_rotation)?,
        convention.to_matrix(euler_rad).map_err(not_rotation)?,
    ];
    let round_trip_residual = rebuilt
        .iter()
        .map(|r| crate::approx::max_abs_diff3(r, &block))
        .fold(0.0, f64::max);
    Ok(RotationForms {
        axis: aa.axis,
        angle_rad: aa.angle_rad,
        quaternion,
        convention,
        euler_rad,
        gimbal_lock: convention.is_locked(euler_rad[1]),
        round_trip_residual,
    })
}

/// `Ok` when `block` is a rotation within [`ROTATION_TOL`]; otherwise what it
/// does instead, checked in the order a student would look: finite, flat,
/// mirrored, sheared (columns not at right angles), scaled.
pub fn why_not_rotation(block: &DMat3) -> Result<(), NotRotation> {
    if !block.is_finite() {
        return Err(NotRotation::NotFinite);
    }
    let det = block.determinant();
    if det.abs() <= ROTATION_TOL {
        return Err(NotRotation::Singular { det });
    }
    if det < 0.0 {
        return Err(NotRotation::Mirror { det });
    }
    let cols = [block.x_axis, block.y_axis, block.z_axis];
    let lengths = cols.map(DVec3::length);
    for pair in [(0, 1), (0, 2), (1, 2)] {
        let cos = cols[pair.0].dot(cols[pair.1]) / (lengths[pair.0] * lengths[pair.1]);
        if cos.abs() > ROTATION_TOL {
            return Err(NotRotation::Shear {
                pair,
                angle_deg: cos.clamp(-1.0, 1.0).acos().to_degrees(),
            });
        }
    }
    if lengths.iter().any(|l| (l - 1.0).abs() > ROTATION_TOL) {
        return Err(NotRotation::Scale { lengths });
    }
    Ok(())
}

/// The quaternion `[w, x, y, z]` as a unit quaternion, or why not: every
/// entry finite, not all zero. Returns it normalized and whether it had to be.
pub fn unit_quaternion(wxyz: [f64; 4]) -> Result<(DQuat, bool), String> {
    if let Some(k) = wxyz.iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "entry {} ({}) is not a finite number; expected four finite numbers w x y z",
            k + 1,
            ["w", "x", "y", "z"][k]
        ));
    }
    let [w, x, y, z] = wxyz;
    // Scaled by the largest entry first, so 1e308 entries do not overflow.
    let largest = wxyz.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let q = DQuat::from_xyzw(x, y, z, w);
    let length = q.length();
    if !(largest > 1e-12) {
        return Err(
            "the quaternion is zero (or too close to zero to give a direction); expected \
             w x y z not all 0, such as 1 0 0 0 for no rotation"
                .to_owned(),
        );
    }
    let normalized = !((length - 1.0).abs() <= 1e-12);
    Ok(((q / largest).normalize(), normalized))
}

/// The rotation of a unit quaternion as a homogeneous 4 × 4 matrix.
pub fn quaternion_matrix4(q: DQuat) -> DMat4 {
    let m = convert::quat_to_matrix(q.normalize()).unwrap_or(DMat3::IDENTITY);
    crate::homogenize(&m)
}

/// Which form of a rotation is copied.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Form {
    /// The unit axis and the angle.
    AxisAngle,
    /// The quaternion, w first.
    Quaternion,
    /// The Euler angles in the forms' convention.
    Euler,
}

/// One form of `forms` in the export formats that have it, as
/// `(format label, text)`: the widget's own text (what its fields read back),
/// NumPy/SciPy, glam and three.js (three.js has no proper Euler orders, so
/// those are left out). Every number is written so it parses back exactly.
pub fn exports(forms: &RotationForms, form: Form) -> Vec<(&'static str, String)> {
    let n = |v: f64| format!("{v:?}");
    let [x, y, z] = forms.axis.to_array().map(n);
    let angle = n(forms.angle_rad);
    let q = forms.quaternion;
    let (qw, qx, qy, qz) = (n(q.w), n(q.x), n(q.y), n(q.z));
    let name = forms.convention.name();
    let [ea, eb, ec] = forms.euler_rad.map(n);
    match form {
        Form::AxisAngle => vec![
            (
                "Text (axis; angle in radians)",
                format!("{x} {y} {z}; {angle}"),
            ),
            (
                "SciPy",
                format!("Rotation.from_rotvec({angle} * np.array([{x}, {y}, {z}]))"),
            ),
            (
                "glam",
                format!("DQuat::from_axis_angle(DVec3::new({x}, {y}, {z}), {angle})"),
            ),
            (
                "three.js",
                format!(
                    "new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3({x}, {y}, {z}), {angle})"
                ),
            ),
        ],
        Form::Quaternion => vec![
            ("Text (w x y z, w first)", format!("{qw} {qx} {qy} {qz}")),
            (
                "SciPy (x, y, z, w: scalar last)",
                format!("Rotation.from_quat([{qx}, {qy}, {qz}, {qw}])"),
            ),
            (
                "glam (x, y, z, w)",
                format!("DQuat::from_xyzw({qx}, {qy}, {qz}, {qw})"),
            ),
            (
                "three.js (x, y, z, w)",
                format!("new THREE.Quaternion({qx}, {qy}, {qz}, {qw})"),
            ),
        ],
        Form::Euler => {
            let mut out = vec![
                (
                    "Text (radians, in the order's sequence)",
                    format!("{ea} {eb} {ec}"),
                ),
                (
                    "SciPy",
                    format!("Rotation.from_euler(\"{name}\", [{ea}, {eb}, {ec}])"),
                ),
            ];
            let upper = forms.convention.order.name();
            let glam_name = match forms.convention.frame {
                EulerFrame::Intrinsic => upper.clone(),
                EulerFrame::Extrinsic => format!("{upper}Ex"),
            };
            out.push((
                "glam",
                format!("DMat3::from_euler(EulerRot::{glam_name}, {ea}, {eb}, {ec})"),
            ));
            if let Some((order, [ax, ay, az])) = three_euler(forms.convention, forms.euler_rad) {
                out.push((
                    "three.js",
                    format!(
                        "new THREE.Euler({}, {}, {}, \"{order}\")",
                        n(ax),
                        n(ay),
                        n(az)
                    ),
                ));
            }
            out
        }
    }
}

/// The same rotation as a three.js `Euler`: its order (intrinsic, as three.js
/// means it) and its angles about x, y and z; `None` for a proper Euler order,
/// which three.js does not have. An extrinsic order is the intrinsic one
/// reversed with the same angles (`xyz` by a, b, c is `ZYX` by c, b, a).
pub fn three_euler(conv: EulerConvention, angles_rad: [f64; 3]) -> Option<(String, [f64; 3])> {
    if conv.is_proper() {
        return None;
    }
    let EulerOrder(a, b, c) = conv.order;
    let order = match conv.frame {
        EulerFrame::Intrinsic => [a, b, c],
        EulerFrame::Extrinsic => [c, b, a],
    };
    let name: String = order
        .iter()
        .map(|ax| ax.letter().to_ascii_uppercase())
        .collect();
    let mut about = [0.0; 3];
    for (k, axis) in [a, b, c].iter().enumerate() {
        about[axis.index()] = angles_rad[k];
    }
    Some((name, about))
}

/// Three Euler angles typed as text, as the `euler` option reads them
/// (`"30deg 45deg 60deg"`, `"pi/6, 0, 1"`); the error says what was wrong.
pub fn parse_euler_angles(text: &str) -> Result<[f64; 3], String> {
    crate::options::values::json_angles3("euler", &serde_json::Value::String(text.to_owned()))
        .map_err(|e| e.message)
}

/// An axis and an angle typed as `"x y z; angle"` (`"0 0 1; 30deg"`), as a
/// unit quaternion `[w, x, y, z]`; the error says which part was wrong.
pub fn parse_axis_angle_quaternion(text: &str) -> Result<[f64; 4], String> {
    let Some((axis_text, angle_text)) = text.split_once(';') else {
        return Err("expected the axis, a ';' and the angle, such as 0 0 1; 30deg".to_owned());
    };
    let axis = crate::parse::parse_vector::<3>(axis_text).map_err(|e| format!("the axis: {e}"))?;
    let angle = crate::parse::parse_angle(angle_text).map_err(|e| format!("the angle: {e}"))?;
    let unit = crate::rodrigues::UnitAxis::new(DVec3::from_array(axis))
        .map_err(|e| format!("the axis: {e}"))?;
    let q = DQuat::from_axis_angle(unit.get(), angle);
    Ok([q.w, q.x, q.y, q.z])
}

/// The unit quaternion `[w, x, y, z]` of Euler angles in `convention`.
pub fn euler_quaternion(
    convention: EulerConvention,
    angles_rad: [f64; 3],
) -> Result<[f64; 4], String> {
    let m = convention
        .to_matrix(angles_rad)
        .map_err(|e| e.to_string())?;
    let q = matrix_to_quat(&m).map_err(|e| e.to_string())?;
    Ok([q.w, q.x, q.y, q.z])
}
