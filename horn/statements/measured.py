"""The statements an experiment of the book supports, by chapter: the kind *measured* of
:func:`horn.statements.support`.  A measured statement is never called proved."""
from typing import NamedTuple


class Measured(NamedTuple):
    """A statement an experiment supports: the cell tagged ``label`` in ``chapter`` asserts ``bound``
    on ``sample`` cases (``sample`` is a literal of the chapter's code)."""

    label: str
    chapter: str
    statement: str
    bound: str
    sample: int


def _measured(*rows):
    return {row[0]: Measured(*row) for row in rows}


#: Statements measured by an experiment, by chapter.
MEASURED = _measured(
    # measured, 00-intro
    # measured, 01-notation
    # measured, 02-pixels-to-rays
    ("meas-opencv-fundamental", "02-pixels-to-rays",
     "On exact pixel pairs of a synthetic calibrated scene, OpenCV's findFundamentalMat(p_r, p_l) with "
     "FM_8POINT returns G = K_l^-T E K_r^-1, and findEssentialMat given both camera matrices returns E, "
     "each up to scale and sign.",
     "after scaling to unit Frobenius norm and choosing the better sign, every entry of G and of E "
     "differs from OpenCV's by < 1e-8, on 30 pixel pairs", 30),
    ("meas-opencv-skew", "02-pixels-to-rays",
     "With OpenCV 5.1, undistortPoints ignored the skew of a camera matrix, and findEssentialMat given a camera "
     "matrix with a skew of 2.5 px returned a wrong E, while E through findFundamentalMat's G was right.",
     "on 30 exact pixel pairs: undistortPoints with and without the skew agree to < 1e-15 and differ from "
     "horn.rays_from_pixels by > 1e-4; findEssentialMat's E differs from the true E by > 1e-5 and E through G "
     "by < 1e-6 (unit Frobenius norm, better sign)", 30),
    ("meas-pixel-noise", "02-pixels-to-rays",
     "For the left camera, f = 1000 px and a 640 x 480 image, one pixel of noise became about 1/f radian of "
     "ray noise per direction within 4 degrees of the optical axis, and less between 18 degrees and the "
     "corners (21.8 degrees).",
     "per-direction RMS angular error of 20000 rays drawn within 4 degrees of the axis within 3% of "
     "sigma_px / f; that of the rays beyond 18 degrees among 20000 drawn uniformly over the image (about a "
     "tenth of them) smaller than within 4 degrees", 20000),
    # measured, 03-worked-example
    ("meas-worked-zero-det", "03-worked-example",
     "The triple-product determinant horn.det is exactly 0 for a share of random essential matrices; for "
     "each of them det(E) E^-T through np.linalg.inv is the zero matrix or has no inverse to use, while the "
     "cross-product cofactors of horn.decompose still give the rotation.",
     "horn.det(E) == 0 for more than 1/10 of 1000 random essential matrices; for every one of them "
     "np.linalg.inv raises or det(E) E^-T is the zero matrix (which, depends on LAPACK), and "
     "horn.decompose recovers R to < 1e-12", 1000),
    # measured, 04-coplanarity
    # measured, 05-essential-matrix
    ("meas-rank-one-cubic", "05-essential-matrix",
     "On random singular matrices U diag(1, tau, 0) V^T the rank-one residual was at most two and a half "
     "times the cubic residual.",
     "cubic residual - 1e-14 <= rank-one residual <= 2.5 x cubic residual + 1e-14 for each of 1000 matrices, "
     "tau uniform in [0, 1], U and V random rotations", 1000),
    ("meas-unconstrained-fit", "05-essential-matrix",
     "Eight-point fits to 50 ray pairs whose left rays carry noise sigma in x and y had median cubic and "
     "determinant residuals growing about in proportion to sigma, and the matrix eq 24 made of them missed "
     "orthonormality by about as much as the cubic residual.",
     "over 15 levels of sigma from 1e-8 to 1e-1, medians of 20 fits per level: cubic residual ~ sigma^p with "
     "0.8 < p < 1.2, det residual ~ sigma^p with 0.7 < p < 1.2 and < 1/2 of the cubic one at each level, "
     "max|R R^T - I| between 0.3 and 5 x the cubic residual at each level", 20),
    # measured, 06-baseline
    ("meas-largest-row", "06-baseline",
     "With b = (1, delta, 0.3) and E perturbed by a relative 1e-12, the row of b b^T with the largest diagonal element "
     "recovers b to the level of the perturbation, while row 2 loses digits as delta = b2 / b1 shrinks.",
     "median relative error from row 1 < 1e-10 at each of 21 values of delta; at delta = 1e-10 the median error "
     "from row 2 > 1000 x that from row 1", 200),
    # measured, 07-baseline-columns
    ("meas-columns-rows", "07-baseline-columns",
     "With E perturbed by a relative 1e-12 and R^T b = (1, 1/2, delta), the baseline from the largest column "
     "cross product was slightly more accurate than the one from the largest row of b b^T.",
     "median relative error from the largest cross product between 0.6 and 1 times that from the largest row, "
     "at each of 21 values of delta from 1e-10 to 1 (0.72 to 0.91 measured); medians over 200 random rotations "
     "per delta", 200),
    ("meas-largest-pair", "07-baseline-columns",
     "With E perturbed by a relative 1e-12, the baseline from the largest column cross product stays "
     "accurate at the level of the perturbation for R^T b = (1, 1/2, delta), while the fixed pair "
     "e1 x e2, which shrinks with delta, loses accuracy.",
     "median relative error of b from the largest pair (and from the rows of b b^T) < 1e-10 at each of "
     "21 values of delta from 1e-10 to 1; at delta = 1e-10 the fixed pair's median error > 1000 x the "
     "largest pair's; medians over 200 random rotations per delta", 200),
    # measured, 08-orientation
    ("meas-wrong-cofactors", "08-orientation",
     "With the cofactor matrix transposed, eq 24 gives matrices far from rotations for random essential matrices.",
     "the largest absolute entry of R~ R~^T - I, R~ = (C^T - B E) / (b . b), is > 0.01 for each of 500 random E, "
     "with a median > 0.5 (about 0.9 measured)", 500),
    ("meas-inverse-cofactors", "08-orientation",
     "The cofactor matrix from cross products of columns is accurate; det(E) E^-T through np.linalg.det and "
     "np.linalg.inv needs the inverse of a singular matrix: where LU meets an exact zero there is none, and where "
     "there is one its accuracy rests on the determinant and the inverse sharing their rounding (not asserted).",
     "relative error (to b . b) of the cross-product cofactors < 1e-14 for all 500 random E; the triple-product "
     "det E is exactly 0 for more than a tenth; inv raises for an E with a zero row", 500),
    # measured, 10-how-many-solutions
    ("meas-positive-per-matrix", "10-how-many-solutions",
     "Of the essential matrices OpenCV's five-point solver returned for exact five-pair sets from random "
     "scenes, none had more than one positive combination, and many had none.",
     "over the essential matrices of 200 exact sets (938 in the book's run): none has more than one positive "
     "combination, and between 1/5 and 3/5 have none (362, 39%, in the book's run)", 200),
    ("meas-positive-counts", "10-how-many-solutions",
     "With OpenCV's five-point solver, exact five-pair sets from random scenes had a positive pose (the "
     "true one) and often more than one; sets of five random ray pairs often had none.",
     "of 200 exact sets: every one has >= 1 positive pose including the true pose, and >= 1/2 have more "
     "than one; of 200 random sets: >= 3/10 have no positive pose", 200),
    # measured, 11-svd-method
    # measured, 12-noisy-essential
    ("meas-projection-svd", "12-noisy-essential",
     "On noisy eight-point estimates, Horn's formulas after the projection onto the nearest essential matrix "
     "gave the same pose as the SVD method on the raw matrix, and the pipeline's median rotation error grew "
     "about in proportion to the noise.",
     "rotations and unit baselines of the two agree to < 1e-9 in each of 160 scenes of 100 ray pairs "
     "(20 per level, 8 levels of sigma from 1e-5 to 10^-1.5); the median rotation error of the pipeline "
     "fits sigma^p with 0.8 < p < 1.2 over the 8 levels", 160),
    ("meas-fitted-not-essential", "12-noisy-essential",
     "With ray noise sigma = 1e-3, the eight-point estimate is not essential, and the matrix eq 24 makes of it "
     "is not a rotation.",
     "horn.is_essential is False for each of 20 scenes of 100 ray pairs, and |R R^T - I| > 1e-5 for the R of "
     "horn.decompose(check=False) in each (besides one scene shown in detail)", 20),
    ("meas-routes-gap", "12-noisy-essential",
     "Projecting onto the essential matrices before Horn's formulas and taking the nearest rotation after them "
     "give different poses: the angle between their rotations is of the order of the error itself and grows "
     "linearly with the noise.",
     "median gap / median rotation error > 0.3 at each of sigma = 1e-4, 1e-3, 1e-2 (about 0.5, 0.5, 0.6 measured), "
     "and the median gap grows like sigma^p with 0.8 < p < 1.2; 50 scenes of 100 ray pairs per level", 50),
    # measured, 13-least-squares
    ("meas-ls-compare", "13-least-squares",
     "In the comparison at 0.5, 1 and 2 px, every method's errors grew with the noise, the eight-point pipeline "
     "and OpenCV USAC were close at 0.5 and 1 px, and at 2 px OpenCV's errors were above the eight-point "
     "pipeline's and least squares'.",
     "median and 90th-percentile errors, rotation and baseline: increasing from level to level for each of the "
     "seven methods; OpenCV's / eight-point's between 2/3 and 1.5 at 0.5 and 1 px; at 2 px OpenCV's > the "
     "eight-point pipeline's and least squares'; 200 scenes of 50 points per level", 200),
    ("meas-ls-ml", "13-least-squares",
     "Against two-view bundle adjustment (maximum likelihood), PoseLib's refinement of the Sampson error with a "
     "least-squares loss ended closest to its rotation and baseline, the book's least-squares fit next, with median errors close "
     "to bundle adjustment's; PoseLib's default Cauchy loss moved further from it as the noise grew.",
     "at each of 0.5, 1 and 2 px, 200 scenes of 50 points, for the rotation and for the baseline: the median angle "
     "between a method's estimate and bundle adjustment's over bundle adjustment's median error (the gap) < 0.01 for PoseLib's least-squares "
     "refinement, between 0.02 and 0.5 for least squares and below that of the eight-point pipeline, OpenCV, "
     "PoseLib with the Cauchy loss and PoseLib's LO-RANSAC; least squares' median errors / bundle adjustment's "
     "between 0.85 and 1.2, the eight-point pipeline's > 1.2; the Cauchy loss's gap increasing with the noise", 200),
    ("meas-ls-ml-edges", "13-least-squares",
     "With a wide field of view the book's least-squares fit moved further from bundle adjustment's pose than with "
     "the usual one, while PoseLib's least-squares Sampson refinement stayed on it.",
     "100 scenes of 50 points at 1 px with fov = 3: least squares' gap (as in meas-ls-ml) > its gap at fov = 1 and "
     "1 px, rotation and baseline; PoseLib's least-squares refinement's gaps < 0.01; least squares' median errors < 1.3 x bundle "
     "adjustment's", 100),
    ("meas-ls-outliers", "13-least-squares",
     "With 10, 30 and 50% outliers among 100 pairs, PoseLib's LO-RANSAC and OpenCV's USAC kept almost no outliers; "
     "with a threshold of 4 px they kept nearly every inlier, and least squares then bundle adjustment on "
     "PoseLib's inliers came close to bundle adjustment on the true inliers; with 1.96 px they lost some inliers "
     "and PoseLib's pipeline's final errors were larger.",
     "100 scenes per fraction, 1 px of noise on the inliers, each outlier's right pixel uniform over the rectangle "
     "of the scene's right pixels: median precision > 0.97 for both estimators at both "
     "thresholds; at 4 px median recall > 0.97 and the median errors of PoseLib + least squares and of PoseLib + "
     "least squares + bundle adjustment < 1.2 x the reference's; at 1.96 px median recall < 0.99; the final "
     "rotation error over the reference's, averaged over the fractions, larger at 1.96 px than at 4 px", 100),
    ("meas-ls-points", "13-least-squares",
     "At one pixel of noise and 15 to 120 points, every method's median error fell with the number of points, "
     "least squares had the lowest of the first three at each count, neither the eight-point pipeline nor OpenCV "
     "was ahead at every count, and least squares stayed close to bundle adjustment.",
     "median rotation and baseline errors decreasing with the count for each of the seven methods; least squares' "
     "< the eight-point pipeline's and OpenCV's at each of 4 counts, its median rotation error <= 0.7 x the "
     "eight-point pipeline's; for rotation and for baseline, the eight-point pipeline's median < OpenCV's at some "
     "but not all counts; least squares' medians between 0.85 and 1.25 x bundle adjustment's, PoseLib's "
     "least-squares refinement's < 1.05 x; 100 scenes per count", 100),
    ("meas-ls-horn-start", "13-least-squares",
     "Horn's method from the 60 icosahedral starts, with no initial guess, found on every one of 100 general and "
     "100 planar scenes a cost no higher than that of its iteration from the true rotation.",
     "cost <= (1 + 1e-6) x the cost from the true rotation, in each of 100 general and 100 planar scenes of 50 "
     "points at 1 px, the right camera's axes turned by a random rotation", 100),
    ("meas-ls-frozen", "13-least-squares",
     "Started from the truth, Horn's frozen-weight iteration and the exact-cost fit ended close together at "
     "|b| = 1 and tens of degrees apart in the baseline at |b| = 0.03; from |b| = 0.1 down the exact fit's "
     "baseline was the closer to the truth; Horn's iteration took more iterations, more as the baseline shortened, "
     "and in a few scenes did not settle in 1,000.",
     "per length (1, 0.3, 0.1, 0.03, 0.01), 100 scenes of 50 points at 1 px: Horn's settled in >= 95, the rest still "
     "stepping > 1e-6 rad over 20 more iterations; at |b| = 1 the median distances between the end poses < 0.25 x "
     "the median errors; the median baseline distance increasing from 1 to 0.03 and > 10 deg there; median "
     "rotation distance < 0.5 deg at every length; exact fit's median baseline error < Horn's at 0.1, 0.03, 0.01; "
     "Horn's median iterations >= the exact fit's at every length and increasing from 1 to 0.03", 100),
    ("meas-ls-pixels", "13-least-squares",
     "With a wide field of view (edges 56 degrees from the axis) Horn's iteration with the pixel weights had smaller "
     "median rotation and baseline errors than with the angular weights, and with the usual one (27 degrees) "
     "errors within 10% of them.",
     "median errors with 1/D_px < with 1/D, rotation and baseline, on 200 scenes of 50 points at 1 px with fov = 3, "
     "and their ratio between 0.9 and 1.1 on 200 with fov = 1; both started from the truth, all settled", 200),
    ("meas-ls-accuracy", "13-least-squares",
     "Least squares on the rays had the smallest median and 90th-percentile rotation and baseline errors of the "
     "first three methods (eight-point + Horn, OpenCV USAC, least squares) at each of 0.5, 1 and 2 px of pixel noise.",
     "median and 90th-percentile errors of least squares < those of the eight-point pipeline and OpenCV, for rotation and "
     "baseline, at each of 3 noise levels; 200 scenes of 50 points per level", 200),
    ("meas-ls-iterations", "13-least-squares",
     "Started from the closed-form pipeline, the least-squares fit converged in few iterations.",
     "each of the 600 fits (200 scenes per level, 3 levels) took < 30 iterations, and the median was <= 10", 200),
    # measured, 14-degenerate-configurations
    ("meas-homography-both", "14-degenerate-configurations",
     "Of the four candidates that the decomposition of a plane's exact homography gives, the true pose put every "
     "point in front of both cameras in each scene, and a second candidate did too in some scenes but not all.",
     "true pose among the candidates with all 60 points in front in each of 200 scenes of a plane n . P = 5 tilted by "
     "up to 0.8; the count of scenes with two such candidates strictly between 0 and 200", 200),
    ("meas-model-choice", "14-degenerate-configurations",
     "On scenes of 60 points from a plane to a relief of 0.3 of the depth, with 1 px of noise, the homography's pose "
     "and the fit of E (its starts including the homography's poses) were both accurate up to a relief of 0.01, "
     "the fit of E from the eight-point starts alone was not, and the fit of E was the more accurate from 0.03; "
     "GRIC chose the homography in most flat scenes and the essential matrix from 0.03, its choice close to the "
     "better route; on flat scenes the plane's other pose was also in front in many scenes and kept in some.",
     "100 scenes per relief (0, 0.003, 0.01, 0.03, 0.1, 0.3): GRIC chose H in > 70 at 0 and 0.003, in 10-80 at "
     "0.01, in <= 5 from 0.03; up to 0.01 median baseline errors of H < 1 deg, of E < 1.5 deg, of E from the "
     "eight-point starts > 20 deg, and the fit of E kept a start from H in > 50; at 0, the eight-point starts alone "
     "ended within 1 deg of the other pose in > 50; both of E's median errors < H's from 0.03; GRIC's choice's median baseline "
     "error <= 1.5 times the better route's at each relief; a fit from the truth at a lower cost in <= 2 of 100 "
     "at each relief; up to 0.01, the other pose all in front in 20-80, and kept by H and by E in 5-50 each", 100),
    # measured, 15-real-image-pair
    ("meas-real-matches", "15-real-image-pair",
     "On the Motorcycle pair, SIFT with a ratio test of 0.8 gave about a thousand matches, and about nine in ten "
     "of those with a ground truth at the left pixel lie within 2 px of the true match.",
     "one image pair: between 900 and 1,200 matches; the share confirmed to 2 px of the matches with a ground "
     "truth between 0.8 and 0.95", 1),
    ("meas-real-ransac", "15-real-image-pair",
     "At a threshold of 1 px, over random orders of the matches, OpenCV's RANSAC and USAC and PoseLib's LO-RANSAC "
     "each kept in the median nearly every confirmed match and few contradicted ones, and most of the "
     "contradicted matches each kept lie on their row, against a minority of all contradicted matches; plain "
     "RANSAC lost more than 2% of the confirmed matches (recall < 0.98) in some orders, USAC and LO-RANSAC in "
     "almost none; dropping the contradicted matches from PoseLib's inliers hardly moved bundle adjustment's pose.",
     "100 random orders of the matches, among those with a ground truth: median precision >= 0.9 and median "
     "recall >= 0.98 for each estimator; of the contradicted matches it kept, a median >= 60% within 1 px of "
     "their row, against <= 50% of all contradicted matches; recall < 0.98 in 10-40% of the orders for plain "
     "RANSAC and <= 5% for the other two; without the contradicted matches PoseLib kept, bundle adjustment's pose "
     "moved by < 0.01 deg (rotation) and < 0.1 deg (baseline)", 100),
    ("meas-real-decomposition", "15-real-image-pair",
     "Of the four solutions of each essential matrix OpenCV's RANSAC and USAC returned, one put the inliers in "
     "front of both cameras and the others almost none, and horn.positive_solution chose recoverPose's pose; "
     "the few matrices that were not essential within horn's tolerance were refused, and decomposed after "
     "horn.nearest_essential.",
     "200 runs (100 orders, two estimators): >= 99% of the inliers in front for one solution, <= 1% for each "
     "other; the positive solution within 1e-6 deg of recoverPose's rotation and baseline; at most 5 matrices "
     "refused, each as not essential", 100),
    ("meas-real-pose", "15-real-image-pair",
     "After USAC or LO-RANSAC every method found the rotation within about 0.1 deg of I and the baseline within "
     "1.2 deg of the x axis in 95% of the orders, least squares and bundle adjustment within 0.04 deg and "
     "0.15 deg; plain RANSAC's own pose was several times further off, and least squares on its inliers left "
     "large baseline errors in some orders; bundle adjustment on the confirmed matches was within 0.07 deg and "
     "0.2 deg.",
     "100 random orders of the matches: 95th percentiles < 0.11 deg (rotation) and < 1.2 deg (baseline) for "
     "every method after USAC or LO-RANSAC, < 0.04 deg and < 0.15 deg for their least-squares and bundle-"
     "adjustment fits; plain RANSAC's median rotation error between 0.2 and 0.4 deg and > 3 x USAC's, the "
     "95th percentile of the baseline error of least squares on its inliers > 0.5 deg; the oracle < 0.07 deg "
     "and < 0.2 deg", 100),
    ("meas-real-limits", "15-real-image-pair",
     "Bundle adjustment's residuals put the keypoints' localisation at about a quarter of a pixel; over "
     "bootstrap resamples of the confirmed matches the rotation scattered by a few hundredths of a degree "
     "and the baseline by about a tenth; the oracle's rotation error, almost all about y, lay beyond the 95th "
     "percentile of that scatter but was reached by a few percent of the resamples, and bundle adjustment on "
     "PoseLib's inliers turned about y by less than half of it; a change of the right camera's c_x by 1 px "
     "hardly turned the rotation, one of its c_y by 1 px turned it by about 0.05 deg about x.",
     "200 bootstrap resamples of the confirmed matches: sigma per coordinate (k - 5 degrees of freedom) between "
     "0.15 and 0.35 px; median rotation scatter between 0.005 and 0.05 deg, median baseline scatter between "
     "0.05 and 0.3 deg; its 95th percentile < the oracle's error <= 4 x the median, and <= 5% of the resamples "
     "as far; the component about y >= 0.95 of the error; f theta x y <= 0.15 px at the worst corner and "
     "<= 0.02 px for the median match; PoseLib's inliers about y <= 0.5 x the oracle's; the confirmed matches' "
     "median row change <= 0.1 px; c_x + 1 px: < 0.001 deg; c_y + 1 px: 0.05-0.06 deg about x, < 0.005 deg "
     "about y and z", 200),
    ("meas-real-depth", "15-real-image-pair",
     "With the pose of bundle adjustment on PoseLib's inliers and the known baseline length, the confirmed "
     "inliers' triangulated depths agree with the disparity's to under 1% in the median, and to a few tenths "
     "of a percent with the true pose; the fitted pose's signed error grows with the depth, as its rotation "
     "about y predicts once the true pose's own errors are added; the contradicted matches that RANSAC kept "
     "have depths off by more than 5% in the median.",
     "one image pair, >= 800 matches: median |relative error| <= 1.2% with the fitted pose and <= 0.5% with the "
     "true pose; the fitted pose's median signed error beyond 4 m > 1.3 x that nearer than 3 m > 0; the "
     "rotation's prediction plus the true pose's median signed error within 0.1 percentage points of the "
     "fitted pose's in both ranges; median >= 5% for the kept contradicted matches", 1),
    ("meas-real-rotated", "15-real-image-pair",
     "With the right camera turned by a known 12 deg rotation, on the matches whose turned pixel stays in the "
     "image, OpenCV's USAC, PoseLib's LO-RANSAC, least squares and bundle adjustment found the rotation within "
     "0.1 deg and the baseline within 0.5 deg, and least squares on the same inliers gave the same rotation "
     "and baseline errors as without the turn.",
     "one image pair: rotation error < 0.1 deg and baseline error < 0.5 deg for each of the four; the same-"
     "inlier rotation and baseline errors equal to < 2e-4 deg, the margin the fits' stopping rule (ftol) allows", 1),
)
