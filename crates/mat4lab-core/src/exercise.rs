//! Checking a student's answer, and naming the mistake it shows.
//!
//! A lesson lists its *parts* (the matrices a task may ask for: for the
//! axis-angle lesson `U`, `U2` and `M`) and, for each part, the classic
//! mistakes (the transposed matrix, the product in the wrong order, the
//! rotation the other way, the translation of an inverse not turned, degrees
//! read as radians), each as the matrix a student who made it would write.
//! [`check`] compares an answer with the part and, when it is wrong, with each
//! mistake: an answer that matches a mistake gets that mistake's feedback.

use glam::{DMat3, DMat4, DVec4};

/// A matrix of any shape, by rows: `grid[i][j]` is row `i`, column `j`.
pub type Grid = Vec<Vec<f64>>;

/// A student's answer: 4 rows of 4 entries, `None` where a blank is unfilled.
/// A part smaller than 4 × 4 takes the top-left entries.
pub type Answer = [[Option<f64>; 4]; 4];

/// The rows of a 4 × 4 matrix.
pub fn grid4(m: &DMat4) -> Grid {
    crate::rows(m).iter().map(|r| r.to_vec()).collect()
}

/// The rows of a 3 × 3 matrix.
pub fn grid3(m: &DMat3) -> Grid {
    crate::rows3(m).iter().map(|r| r.to_vec()).collect()
}

/// Numbers as a column.
pub fn column(values: &[f64]) -> Grid {
    values.iter().map(|x| vec![*x]).collect()
}

/// A 4-vector as a column.
pub fn column4(v: DVec4) -> Grid {
    column(&v.to_array())
}

/// The transpose of a grid.
pub fn transposed(g: &Grid) -> Grid {
    let cols = g.first().map_or(0, Vec::len);
    (0..cols)
        .map(|j| g.iter().filter_map(|row| row.get(j).copied()).collect())
        .collect()
}

/// A matrix a task may ask for.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// Its name in a task's `of` (`"M"`, `"MN"`, `"inverse"`).
    pub name: &'static str,
    /// What it is, in words.
    pub label: &'static str,
    /// Its entries.
    pub grid: Grid,
}

/// The classic mistakes a task's check reports by name (its `mistake`): the
/// ids of the exercise contract.
#[derive(Debug, Clone, Copy, PartialEq, Eq, strum::EnumIter)]
pub enum MistakeKind {
    /// The transpose of the expected matrix, or of its 3 × 3 block.
    Transposed,
    /// The product in the other order.
    Order,
    /// The rotation by −α about the same axis (the left-hand rule).
    OppositeAngle,
    /// An inverse whose last column is −t instead of −Mᵀ t (or a shift that
    /// was not turned with the rotation).
    TranslationNotRotated,
    /// Degrees read as radians, or the other way round.
    DegreesAsRadians,
}

impl MistakeKind {
    /// The id a check reports: `"transposed"`, `"order"`, `"opposite-angle"`,
    /// `"translation-not-rotated"` or `"degrees-as-radians"`.
    pub fn id(self) -> &'static str {
        match self {
            MistakeKind::Transposed => "transposed",
            MistakeKind::Order => "order",
            MistakeKind::OppositeAngle => "opposite-angle",
            MistakeKind::TranslationNotRotated => "translation-not-rotated",
            MistakeKind::DegreesAsRadians => "degrees-as-radians",
        }
    }
}

/// A classic mistake: what a student who made it would write for a part.
#[derive(Debug, Clone, PartialEq)]
pub struct Mistake {
    /// A stable name for the mistake itself (`"transposed"`,
    /// `"axis-not-normalized"`), reported as a check's `cause`.
    pub id: &'static str,
    /// Which of the contract's mistakes it is, if one: reported as a check's
    /// `mistake` (`None`: a mistake of its own, reported by its cause alone).
    pub kind: Option<MistakeKind>,
    /// What went wrong and what is right, for the student.
    pub feedback: &'static str,
    /// The entries a student who made it would write.
    pub grid: Grid,
}

impl Mistake {
    /// The part transposed: rows where the columns belong.
    pub fn transposed(part: &Grid) -> Self {
        Mistake {
            id: "transposed",
            kind: Some(MistakeKind::Transposed),
            feedback: "Your matrix is the transpose of the right one: its rows are the right \
                       matrix's columns. Entry M_ij sits in row i, column j.",
            grid: transposed(part),
        }
    }

    /// A 4 × 4 part with its 3 × 3 block transposed and the rest kept: the
    /// block's rows written as its columns (`None` for another shape).
    pub fn block_transposed(part: &Grid) -> Option<Self> {
        if part.len() != 4 || part.iter().any(|row| row.len() != 4) {
            return None;
        }
        let mut grid = part.clone();
        for (i, row) in grid.iter_mut().enumerate().take(3) {
            for (j, x) in row.iter_mut().enumerate().take(3) {
                *x = part[j][i];
            }
        }
        Some(Mistake {
            id: "block-transposed",
            kind: Some(MistakeKind::Transposed),
            feedback: "The 3 × 3 block is transposed: its rows are the right block's columns. \
                       Column j of the block is where the matrix takes axis j.",
            grid,
        })
    }
}

/// What an answer is.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// Every blank is right, within the tolerance.
    Correct,
    /// Some blanks are not filled in (row, column).
    Incomplete {
        /// The unfilled blanks.
        unfilled: Vec<(usize, usize)>,
    },
    /// The answer is what a known mistake gives.
    Mistake {
        /// The mistake's own name (the check's `cause`).
        id: &'static str,
        /// The contract's id, if it is one of those mistakes.
        kind: Option<MistakeKind>,
        /// What went wrong, for the student.
        feedback: &'static str,
        /// The blanks that are wrong.
        wrong: Vec<(usize, usize)>,
    },
    /// The answer is wrong, and no known mistake explains it.
    Wrong {
        /// The blanks that are wrong.
        wrong: Vec<(usize, usize)>,
    },
}

/// Whether `(i, j)` is an entry of `grid`.
fn within(grid: &Grid, (i, j): (usize, usize)) -> bool {
    grid.get(i).is_some_and(|row| j < row.len())
}

/// The blanks of `answer` that differ from `grid` by more than `tol` (a NaN
/// or an entry outside the grid differs).
fn differing(
    grid: &Grid,
    answer: &Answer,
    blanks: &[(usize, usize)],
    tol: f64,
) -> Vec<(usize, usize)> {
    blanks
        .iter()
        .copied()
        .filter(|&(i, j)| {
            let want = grid.get(i).and_then(|row| row.get(j));
            let have = answer.get(i).and_then(|row| row.get(j)).copied().flatten();
            match (want, have) {
                (Some(w), Some(h)) => !crate::approx::approx_eq(*w, h, tol),
                _ => true,
            }
        })
        .collect()
}

/// Checks `answer` against `part` on the `blanks` (every entry of the part
/// when empty), each within `tol`; a wrong answer is compared with each of
/// `mistakes` in turn, and the first that explains every blank names it (a
/// mistake that gives the right entries on these blanks explains nothing).
pub fn check(
    part: &Part,
    mistakes: &[Mistake],
    answer: &Answer,
    blanks: &[(usize, usize)],
    tol: f64,
) -> Verdict {
    let all: Vec<(usize, usize)> = part
        .grid
        .iter()
        .enumerate()
        .flat_map(|(i, row)| (0..row.len()).map(move |j| (i, j)))
        .collect();
    let blanks: Vec<(usize, usize)> = if blanks.is_empty() {
        all
    } else {
        blanks
            .iter()
            .copied()
            .filter(|b| within(&part.grid, *b))
            .collect()
    };
    let unfilled: Vec<(usize, usize)> = blanks
        .iter()
        .copied()
        .filter(|&(i, j)| {
            answer
                .get(i)
                .and_then(|r| r.get(j))
                .copied()
                .flatten()
                .is_none()
        })
        .collect();
    if !unfilled.is_empty() {
        return Verdict::Incomplete { unfilled };
    }
    let wrong = differing(&part.grid, answer, &blanks, tol);
    if wrong.is_empty() {
        return Verdict::Correct;
    }
    for m in mistakes {
        let explains = differing(&m.grid, answer, &blanks, tol).is_empty();
        let distinct = !differing(&m.grid, &answer_of(&part.grid), &blanks, tol).is_empty();
        if explains && distinct {
            return Verdict::Mistake {
                id: m.id,
                kind: m.kind,
                feedback: m.feedback,
                wrong,
            };
        }
    }
    Verdict::Wrong { wrong }
}

/// A grid as a filled-in answer (entries beyond 4 × 4 are dropped).
pub fn answer_of(grid: &Grid) -> Answer {
    let mut out = [[None; 4]; 4];
    for (i, row) in grid.iter().take(4).enumerate() {
        for (j, x) in row.iter().take(4).enumerate() {
            out[i][j] = Some(*x);
        }
    }
    out
}

/// Drops the mistakes that give the same entries as an earlier one (within
/// `tol`) or as the part itself: one answer, one name.
pub fn distinct(part: &Grid, mistakes: Vec<Mistake>, tol: f64) -> Vec<Mistake> {
    let same = |a: &Grid, b: &Grid| {
        a.len() == b.len()
            && a.iter().zip(b).all(|(x, y)| {
                x.len() == y.len()
                    && x.iter()
                        .zip(y)
                        .all(|(p, q)| crate::approx::approx_eq(*p, *q, tol))
            })
    };
    let mut out: Vec<Mistake> = Vec::new();
    for m in mistakes {
        if !same(&m.grid, part) && !out.iter().any(|o| same(&o.grid, &m.grid)) {
            out.push(m);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn part(grid: Grid) -> Part {
        Part {
            name: "M",
            label: "M",
            grid,
        }
    }

    #[test]
    fn a_transposed_answer_is_named() {
        let g = vec![vec![1.0, 2.0], vec![3.0, 4.0]];
        let p = part(g.clone());
        let mistakes = vec![Mistake::transposed(&g)];
        assert_eq!(
            check(&p, &mistakes, &answer_of(&g), &[], 1e-3),
            Verdict::Correct
        );
        let v = check(&p, &mistakes, &answer_of(&transposed(&g)), &[], 1e-3);
        assert!(
            matches!(v, Verdict::Mistake { id: "transposed", ref wrong, .. } if wrong == &[(0, 1), (1, 0)]),
            "{v:?}"
        );
        // The diagonal alone cannot tell a transpose.
        let diag = check(
            &p,
            &mistakes,
            &answer_of(&transposed(&g)),
            &[(0, 0), (1, 1)],
            1e-3,
        );
        assert_eq!(diag, Verdict::Correct);
        let mut other = answer_of(&g);
        other[0][1] = Some(9.0);
        assert_eq!(
            check(&p, &mistakes, &other, &[], 1e-3),
            Verdict::Wrong {
                wrong: vec![(0, 1)]
            }
        );
        other[1][1] = None;
        assert_eq!(
            check(&p, &mistakes, &other, &[], 1e-3),
            Verdict::Incomplete {
                unfilled: vec![(1, 1)]
            }
        );
    }

    #[test]
    fn blanks_outside_the_part_and_nan_answers_are_handled() {
        let g = vec![vec![1.0], vec![2.0]];
        let p = part(g.clone());
        assert_eq!(
            check(&p, &[], &answer_of(&g), &[(0, 0), (3, 3)], 1e-3),
            Verdict::Correct
        );
        let mut a = answer_of(&g);
        a[1][0] = Some(f64::NAN);
        assert_eq!(
            check(&p, &[], &a, &[], 1e-3),
            Verdict::Wrong {
                wrong: vec![(1, 0)]
            }
        );
    }

    #[test]
    fn distinct_keeps_one_mistake_per_answer() {
        let g = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
        let kept = distinct(&g, vec![Mistake::transposed(&g)], 1e-9);
        assert!(kept.is_empty(), "the identity's transpose is the identity");
    }
}
