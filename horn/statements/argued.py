"""The statements the book proves in words, by chapter: the kind *argued* of :func:`horn.statements.support`."""
from typing import NamedTuple


class Argued(NamedTuple):
    """A statement proved in words: the label of its statement box in ``chapter``, which a
    ``{prf:proof}`` box with the written argument follows directly."""

    label: str
    chapter: str
    statement: str


def _argued(*rows):
    return {row[0]: Argued(*row) for row in rows}


#: Statements proved in words, by chapter.
ARGUED = _argued(
    # argued, 00-intro
    # argued, 01-notation
    ("claim-swap-cameras", "01-notation",
     "With the two cameras exchanged the pose is R' = R^T, b' = -R^T b, and its essential matrix is "
     "[-R^T b]x R^T = E^T, because a rotation preserves cross products: [R^T b]x = R^T B R."),
    # argued, 02-pixels-to-rays
    # argued, 03-worked-example
    # argued, 04-coplanarity
    ("claim-every-rotation", "04-coplanarity",
     "Every rotation is M(q)/(q . q) for a non-zero quaternion q: by Euler's theorem it turns through some theta "
     "about a unit axis w (det(R - I) = 0), that turn is Rodrigues' formula, and q = (cos theta/2, sin theta/2 w) "
     "gives it; the half-turns have q0 = 0."),
    ("claim-coplanar-alpha-zero", "04-coplanarity",
     "If the rays meet (eq 1) with alpha = 0, then b = -beta r' and the triple product [l b r'] vanishes for every l."),
    # argued, 05-essential-matrix
    ("claim-jacobian-rank", "05-essential-matrix",
     "The Jacobian of (b, q) -> B M(q)/(q . q) has rank at most six wherever q != 0 (the scale of q is in its kernel), "
     "rank six at the rational point b = (1, -2, 3), q = (1, 2, -1, 3), hence on a dense open set, where by the "
     "constant-rank theorem the map sends a small neighbourhood onto a six-dimensional manifold of essential "
     "matrices; and rank three at b = 0."),
    ("claim-cubic-converse", "05-essential-matrix",
     "A non-zero real 3x3 matrix with 2 E E^T E - Tr(E E^T) E = 0 has singular values s, s, 0 with s > 0, and every such "
     "matrix is B R with |b| = s; so a non-zero matrix is essential exactly when it satisfies the cubic constraint."),
    ("claim-scalar-test", "05-essential-matrix",
     "For a real 3x3 E with det E = 0 and singular values s1, s2, 0, (Tr E E^T)^2 - 2 Tr((E E^T)^2) = -(s1^2 - s2^2)^2 "
     "(claim-scalar/singular, with E E^T = U Sigma^2 U^T and U a rotation); so a non-zero E is essential exactly "
     "when det E = 0 and this scalar vanishes (claim-det, claim-scalar, claim-cubic-converse)."),
    ("claim-rank-one-test", "05-essential-matrix",
     "A non-zero real 3x3 E is essential exactly when N = Tr(E E^T)/2 I - E E^T is an outer product b b^T: "
     "eq 12 one way; the other way E E^T = (b . b) I - b b^T has eigenvalues b . b, b . b, 0 (claim-rank-one), "
     "and claim-cubic-converse applies."),
    ("claim-rank-one-bound", "05-essential-matrix",
     "For a non-zero real 3x3 E with det E = 0, with b read off N by eq 13 from the row of its largest diagonal "
     "element, the rank-one residual |N - b b^T|_F / (sqrt 2 Tr N) is at least the cubic residual delta/lambda "
     "(the Schur complement of N_kk has determinant -lambda delta^2 / N_kk), with equality for diag(1, tau, 0)."),
    # argued, 06-baseline
    ("claim-largest-diagonal", "06-baseline",
     "For b != 0 the largest diagonal element of b b^T is at least b . b / 3, so it is not zero: the three "
     "diagonal elements b_i^2 add up to the trace b . b."),
    # argued, 07-baseline-columns
    ("claim-rotation-columns", "07-baseline-columns",
     "The columns of a rotation satisfy r1 x r2 = r3, r2 x r3 = r1, r3 x r1 = r2 (orthonormal columns, and the "
     "sign is the triple product [r1 r2 r3] = det R = +1); for a reflection each carries a minus sign."),
    ("claim-largest-pair", "07-baseline-columns",
     "For b != 0 the largest of e2 x e3, e3 x e1, e1 x e2 has length at least |b|^2 / sqrt(3), so it is not zero: "
     "the lengths are |r_k . b| |b| and the (r_k . b)^2 add up to b . b."),
    # argued, 08-orientation
    ("claim-wrong-cofactors", "08-orientation",
     "For b != 0 and a rotation R, the matrix (C^T - B E) / (b . b) that eq 24 gives with the cofactor matrix "
     "transposed is a rotation exactly when R^T b = +-b (exactly when R^T b b^T is symmetric), and then it is R."),
    # argued, 09-solutions
    ("claim-at-most-two", "09-solutions",
     "If E = B R with b != 0 and R a rotation, then any decomposition E = B' R' with R' a rotation has "
     "b' = b and R' = R_+, or b' = -b and R' = R_-: E alone fixes b b^T (claim-two/outer), and E with "
     "+-b fixes R (claim-two/rotation, eq 25)."),
    # argued, 10-how-many-solutions
    ("claim-one-positive", "10-how-many-solutions",
     "Under the hypotheses of claim-positive and with beta != 0, the depths under (-b, R_-) are (-kappa alpha, "
     "kappa beta) (the depths are linear in the baseline, and F(-b) = F(b)); the four depth pairs have four "
     "different sign patterns, so exactly one of the four combinations puts the point in front of both cameras. "
     "l is parallel to F r' only for r' along b or a point equally far from both centres (b . b + 2 beta b . r' = 0)."),
    # argued, 11-svd-method
    # argued, 12-noisy-essential
    ("claim-nearest-singular-vectors", "12-noisy-essential",
     "Of all essential matrices, U diag(s, s, 0) V^T with s = (s1 + s2)/2 is nearest in the Frobenius norm to "
     "the fitted matrix E~ = U diag(s1, s2, s3) V^T (s1 >= s2 >= s3 >= 0): by von Neumann's trace inequality (cited) "
     "the nearest one with singular values s, s, 0 for a given s > 0 has the singular vectors of E~, and "
     "claim-nearest fits s."),
    # argued, 13-least-squares
    ("claim-ls-variance", "13-least-squares",
     "For unit rays with independent errors of mean zero and variance sigma^2 in each direction across each ray, "
     "the residual t = l . (b x r') has, to first order in the errors, the variance sigma^2 D with "
     "D = |b x r'|^2 + |b x l|^2 - 2 t^2 (from the perpendicular parts of b x r' and l x b, claim-ls-weights)."),
    ("claim-ls-zero-set", "13-least-squares",
     "For unit rays l, r' and a unit baseline b, D = 0 exactly when both rays lie along the baseline (t = 0) or "
     "when l, r' and b are mutually perpendicular (|t| = 1): D is the sum of the squared lengths of "
     "b x r' - t l and l x b - t r' (claim-ls-sum-of-squares)."),
    ("claim-ls-pixel-variance", "13-least-squares",
     "With independent errors of mean zero and variance sigma^2 in each pixel coordinate of both images and equal "
     "focal lengths f, the residual t~ = l~^T E r~ of the rays with unit z has, to first order, the variance "
     "(sigma/f)^2 (|P E r~|^2 + |P E^T l~|^2), P = diag(1, 1, 0), so t~^2 over it is Sampson's distance; for unit "
     "rays it equals t^2 / D_pix (claim-ls-pixels)."),
    ("claim-frozen-weights", "13-least-squares",
     "A stationary point of sum t_k^2 / D_k satisfies sum (t_k / D_k) grad t_k - (t_k^2 / 2 D_k^2) grad D_k = 0, "
     "while re-weighting with w_k = 1/D_k frozen during each step can rest only where sum (t_k / D_k) grad t_k = 0; "
     "the conditions differ by sum (t_k^2 / 2 D_k^2) grad D_k."),
    ("claim-ba-schur", "13-least-squares",
     "With the points' 3x3 blocks V_k invertible, the damped normal equations of bundle adjustment are solved "
     "exactly by the pose step of the reduced system (U - sum W_k V_k^-1 W_k^T) dp = -(g_p - sum W_k V_k^-1 g_k) "
     "and then dX_k = -V_k^-1 (g_k + W_k^T dp): block elimination of the points."),
    # argued, 14-degenerate-configurations
    ("claim-ranks", "14-degenerate-configurations",
     "For k >= 8 ray pairs the eight-point system has rank at most 6 on a plane or with a shared centre and at most 7 "
     "on the critical surface of a second pose (claim-planar, claim-critical); outside a set of measure zero of each "
     "family the rank is exactly 6, 6 and 7, and 8 in general position: each minor is a rational function of the "
     "family's rational parameters, non-zero at an exact rational example of each family (the cell computes its rank)."),
)
