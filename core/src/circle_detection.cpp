#include "handeye/core/circle_detection.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace handeye {
namespace {

constexpr double kPi = std::numbers::pi;

// Bilinear sample of an 8-bit image; false outside.
bool sample(const cv::Mat& g, double u, double v, double& out) {
  if (u < 0 || v < 0 || u > g.cols - 1.001 || v > g.rows - 1.001) return false;
  const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
  const double fu = u - u0, fv = v - v0;
  const uchar* r0 = g.ptr<uchar>(v0) + u0;
  const uchar* r1 = g.ptr<uchar>(v0 + 1) + u0;
  out = (1 - fv) * ((1 - fu) * r0[0] + fu * r0[1]) + fv * ((1 - fu) * r1[0] + fu * r1[1]);
  return true;
}

struct Ellipse {
  Eigen::Vector2d c;
  double a = 0, b = 0;  // semi-axes, a >= b
  double theta = 0;     // of axis a
};

Ellipse from_rotated_rect(const cv::RotatedRect& r) {
  Ellipse e;
  e.c = {r.center.x, r.center.y};
  double w = r.size.width / 2.0, h = r.size.height / 2.0;
  double t = r.angle * kPi / 180.0;
  if (h > w) {
    std::swap(w, h);
    t += kPi / 2.0;
  }
  e.a = w;
  e.b = h;
  e.theta = std::remainder(t, kPi);
  return e;
}

// Least-squares conic through the points (algebraic distance, constant term fixed, on points
// centred and scaled for conditioning), as an ellipse. A 5 x 5 solve: cv::fitEllipse does an SVD
// through LAPACK, which was a large share of the refinement. Falls back to cv::fitEllipse when
// the conic is not an ellipse.
Ellipse fit_ellipse(const std::vector<cv::Point2f>& pts) {
  const double n = static_cast<double>(pts.size());
  double mx = 0, my = 0;
  for (const auto& p : pts) {
    mx += p.x;
    my += p.y;
  }
  mx /= n;
  my /= n;
  double ss = 0;
  for (const auto& p : pts) ss += (p.x - mx) * (p.x - mx) + (p.y - my) * (p.y - my);
  const double scale = std::sqrt(ss / (2 * n));
  if (!(scale > 0)) return from_rotated_rect(cv::fitEllipse(pts));
  // Normal equations of the rows (u², uv, v², u, v): their entries are the 14 moments below
  // (summed directly: Eigen's generic rank update was a visible share of the refinement).
  double u4 = 0, u3v = 0, u2v2 = 0, uv3 = 0, v4 = 0, u3 = 0, u2v = 0, uv2 = 0, v3 = 0, u2 = 0,
         uv = 0, v2 = 0, su = 0, sv = 0;
  const double inv = 1.0 / scale;
  for (const auto& p : pts) {
    const double u = (p.x - mx) * inv, v = (p.y - my) * inv;
    const double uu = u * u, uvp = u * v, vv = v * v;
    u4 += uu * uu;
    u3v += uu * uvp;
    u2v2 += uu * vv;
    uv3 += uvp * vv;
    v4 += vv * vv;
    u3 += uu * u;
    u2v += uu * v;
    uv2 += u * vv;
    v3 += vv * v;
    u2 += uu;
    uv += uvp;
    v2 += vv;
    su += u;
    sv += v;
  }
  Eigen::Matrix<double, 5, 5> m;
  m << u4, u3v, u2v2, u3, u2v,   //
      u3v, u2v2, uv3, u2v, uv2,  //
      u2v2, uv3, v4, uv2, v3,    //
      u3, u2v, uv2, u2, uv,      //
      u2v, uv2, v3, uv, v2;
  const Eigen::Matrix<double, 5, 1> rhs(u2, uv, v2, su, sv);
  const Eigen::Matrix<double, 5, 1> c = m.ldlt().solve(rhs);
  // A u² + B uv + C v² + D u + E v = 1.
  const double a = c[0], b = c[1], cc = c[2], d = c[3], e = c[4];
  const double det = 4 * a * cc - b * b;
  if (!(det > 0) || !c.allFinite()) return from_rotated_rect(cv::fitEllipse(pts));
  const double u0 = (b * e - 2 * cc * d) / det, v0 = (b * d - 2 * a * e) / det;
  const double k = 1 - 0.5 * (d * u0 + e * v0);  // A x² + B xy + C y² = k about the centre
  const double mean = 0.5 * (a + cc), diff = 0.5 * (a - cc);
  const double root = std::sqrt(diff * diff + 0.25 * b * b);
  const double l_small = mean - root, l_large = mean + root;
  if (!(k > 0) || !(l_small > 0)) return from_rotated_rect(cv::fitEllipse(pts));
  Ellipse out;
  out.c = {mx + scale * u0, my + scale * v0};
  out.a = scale * std::sqrt(k / l_small);  // along the eigenvector of the smaller eigenvalue
  out.b = scale * std::sqrt(k / l_large);
  out.theta = std::remainder(0.5 * std::atan2(-b, cc - a), kPi);
  return out;
}

// Radius of the ellipse along the unit direction (cu, sv) from its centre, with ct, st the
// cosine and sine of its axis angle.
double radius_along(const Ellipse& e, double ct, double st, double cu, double sv) {
  const double cd = cu * ct + sv * st, sd = sv * ct - cu * st;  // cos, sin of (phi - theta)
  const double cb = e.b * cd, sa = e.a * sd;
  return e.a * e.b / std::sqrt(cb * cb + sa * sa);
}

// Unit ray directions at angles 2π i / rays, computed once per ray count and thread.
const std::vector<Eigen::Vector2d>& ray_directions(int rays) {
  thread_local std::vector<std::vector<Eigen::Vector2d>> tables;
  if (static_cast<int>(tables.size()) <= rays) tables.resize(rays + 1);
  std::vector<Eigen::Vector2d>& t = tables[rays];
  if (t.empty())
    for (int i = 0; i < rays; ++i) {
      const double phi = 2 * kPi * i / rays;
      t.emplace_back(std::cos(phi), std::sin(phi));
    }
  return t;
}

// The q-quantile by selection; reorders v (callers pass scratch vectors).
double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::ptrdiff_t>(std::clamp(q, 0.0, 1.0) * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// Half width and step (px) of the window about a ray's level crossing over which the edge is
// located as the centroid of the intensity drop (see refine), in the last pass only: 1.5 px
// covers a sharp edge's transition and a pixel either side. Measured on the simulated camera's
// taught poses (20 trials): centre bias 0.015 -> 0.006 px RMS, noise 0.0067 -> 0.0080 px per
// axis; a 1.25 px half width left 0.008 px of bias, 1.75 px added noise; 0.25 px steps and both
// passes gave the same at four times the samples.
constexpr double kDropHalfWidth = 1.5, kDropStep = 0.5;

// The edge along a ray near its level crossing `t`: the centroid of the intensity drop
// I(t + δ) − I(t) over the window, walking inward. For a symmetric blur the drop is that blur's
// profile, centred on the edge, as the level crossing is; but the crossing reads two samples,
// and where a sharp edge cuts the pixel grid decides where their interpolation crosses, by up to
// 0.1 px per ray (0.05 px RMS on clean renders, which the ellipse fit averages only to ~0.015 px
// per centre, the same in every frame of the pose). The centroid integrates the whole
// transition. False (keep the crossing) when the window leaves the image or shows no drop.
template <typename At>
bool drop_centroid(const At& at, double& t) {
  constexpr int kSteps = static_cast<int>(2 * kDropHalfWidth / kDropStep);  // samples − 1
  const double start = t + kDropHalfWidth;
  double num = 0, den = 0, before;
  if (!at(start, before)) return false;
  for (int k = 1; k <= kSteps; ++k) {
    const double tt = start - k * kDropStep;
    double s;
    if (!at(tt, s)) return false;
    if (before > s) {  // rises (noise, the cross) do not count
      num += (before - s) * (tt + 0.5 * kDropStep);
      den += before - s;
    }
    before = s;
  }
  if (!(den > 0)) return false;
  t = num / den;
  return true;
}

// Sub-pixel outline: along rays from the centre, walk inward from outside the disc and take the
// first crossing of the level halfway between the local background and the disc's dark level
// (the cross inside the disc is never reached first), then the centroid of the intensity drop
// about it (drop_centroid). Both lie on the true edge for a symmetric blur, so the ellipse
// fitted to them is unbiased by blur and anti-aliasing.
// The walk goes in whole pixels until it passes below the level, then in fifths of a pixel
// back over that last pixel: the same crossing as a fine walk throughout at a fifth of the
// samples. Ray directions come from one table per pass instead of sines and cosines per sample.
bool refine(const cv::Mat& g, Ellipse& e, double& edge_width, double& coverage) {
  std::vector<double> inner, outer, valid_outer, res, res_sorted;
  std::vector<cv::Point2f> pts, kept;
  std::vector<double> radius;
  for (int pass = 0; pass < 2; ++pass) {
    const int rays = std::clamp(static_cast<int>(2 * kPi * e.a), 32, 180);
    const std::vector<Eigen::Vector2d>& dir = ray_directions(rays);
    radius.resize(rays);
    const double ct = std::cos(e.theta), st = std::sin(e.theta);
    for (int i = 0; i < rays; ++i) radius[i] = radius_along(e, ct, st, dir[i].x(), dir[i].y());
    inner.clear();
    for (int i = 0; i < rays; ++i)
      for (double f : {0.3, 0.45, 0.6}) {
        double s;
        const double rr = f * radius[i];
        if (sample(g, e.c.x() + rr * dir[i].x(), e.c.y() + rr * dir[i].y(), s)) inner.push_back(s);
      }
    if (inner.size() < 16) return false;
    const double lo = percentile(inner, 0.3);
    outer.assign(rays, -1.0);
    valid_outer.clear();
    for (int i = 0; i < rays; ++i) {
      double o[3];
      int n = 0;
      for (double f : {1.35, 1.5, 1.65}) {
        const double rr = radius[i] * f + 1.0;
        if (sample(g, e.c.x() + rr * dir[i].x(), e.c.y() + rr * dir[i].y(), o[n])) ++n;
      }
      if (n == 3) {
        // The brightest of the three: what darkens a sample out here is something else (the
        // board's edge, which the larger origin circle's ring reaches on two sides, a
        // neighbour, a label), and a level taken from it sets this ray's crossing inward, on
        // one side only: the centre moved by ~0.03 px with the median. All three dark: the ray
        // is dropped below. Noise raises every ray's level alike, which leaves the centre.
        outer[i] = std::max({o[0], o[1], o[2]});
        valid_outer.push_back(outer[i]);
      }
    }
    if (valid_outer.size() < 16) return false;
    const double hi_med = percentile(valid_outer, 0.5);
    if (hi_med - lo < 4.0) return false;
    pts.clear();
    double width_sum = 0.0;
    int width_n = 0;
    for (int i = 0; i < rays; ++i) {
      if (outer[i] < 0 || outer[i] - lo < 0.5 * (hi_med - lo)) continue;
      const double hi = std::min(outer[i], hi_med + 0.5 * (hi_med - lo));
      const double level = 0.5 * (lo + hi), l75 = lo + 0.75 * (hi - lo),
                   l25 = lo + 0.25 * (hi - lo);
      const double r = radius[i];
      const double cu = dir[i].x(), sv = dir[i].y(), cx = e.c.x(), cy = e.c.y();
      auto at = [&](double t, double& s) { return sample(g, cx + t * cu, cy + t * sv, s); };
      const double t_end = 0.5 * r;
      double t = r * 1.3 + 1.0, s = 0, prev = -1, prev_t = t;
      double t75 = -1;
      bool found = false;
      // Whole pixels to the first sample below the level, then fifths over the last pixel.
      while (t > t_end) {
        if (!at(t, s)) break;
        if (t75 < 0 && s < l75) t75 = t;
        if (prev >= level && s < level) {
          double fp = prev, ft = prev_t;
          for (double tf = prev_t - 0.2; tf > t - 0.1; tf -= 0.2) {
            double fs;
            if (!at(tf, fs)) break;
            if (fp >= level && fs < level) {
              double tc = ft - 0.2 * (fp - level) / (fp - fs);
              if (pass == 1) drop_centroid(at, tc);
              pts.emplace_back(static_cast<float>(cx + tc * cu), static_cast<float>(cy + tc * sv));
              found = true;
              break;
            }
            fp = fs;
            ft = tf;
          }
          if (found) break;
        }
        prev = s;
        prev_t = t;
        t -= 1.0;
      }
      if (!found) continue;
      // Edge width (25 %-75 % transition) for the diagnosis, in whole pixels past the crossing.
      for (double tw = t; tw > t_end && t75 > 0; tw -= 1.0) {
        double sw;
        if (!at(tw, sw)) break;
        if (sw < l25) {
          width_sum += t75 - tw;
          ++width_n;
          break;
        }
      }
    }
    if (pts.size() < 12) return false;
    Ellipse fit = fit_ellipse(pts);
    // Drop rays that hit something else (a neighbour's label, a notch) and fit again.
    for (int k = 0; k < 2; ++k) {
      res.resize(pts.size());
      const double fct = std::cos(fit.theta), fst = std::sin(fit.theta);
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const Eigen::Vector2d d(pts[i].x - fit.c.x(), pts[i].y - fit.c.y());
        const double r = d.norm();
        const Eigen::Vector2d u = r > 0 ? Eigen::Vector2d(d / r) : Eigen::Vector2d(1, 0);
        res[i] = std::abs(r - radius_along(fit, fct, fst, u.x(), u.y()));
      }
      res_sorted = res;
      const double mad = percentile(res_sorted, 0.5);
      kept.clear();
      for (std::size_t i = 0; i < pts.size(); ++i)
        if (res[i] <= 3.0 * 1.4826 * mad + 0.05) kept.push_back(pts[i]);
      if (kept.size() == pts.size() || kept.size() < 12) break;
      pts.swap(kept);
      fit = fit_ellipse(pts);
    }
    if (!std::isfinite(fit.c.x()) || (fit.c - e.c).norm() > 0.5 * e.b + 1.0 ||
        fit.a > 1.5 * e.a + 1.0 || fit.b < 0.5 * e.b)
      return false;
    e = fit;
    edge_width = width_n > 0 ? width_sum / width_n : 0.0;
    coverage = static_cast<double>(pts.size()) / rays;
  }
  return true;
}

// Grey level range and sharpness of the smoothed image, for the failure diagnosis.
void image_quality(const cv::Mat& smooth, CircleDetectionStats& st) {
  cv::Mat hist;
  const int channels[] = {0};
  const int size[] = {256};
  const float range[] = {0, 256};
  const float* ranges[] = {range};
  cv::calcHist(&smooth, 1, channels, cv::Mat(), hist, 1, size, ranges);
  const double total = static_cast<double>(smooth.total());
  double acc = 0, p1 = 0, p99 = 255;
  bool got1 = false;
  for (int i = 0; i < 256; ++i) {
    acc += hist.at<float>(i);
    if (!got1 && acc >= 0.01 * total) {
      p1 = i;
      got1 = true;
    }
    if (acc >= 0.99 * total) {
      p99 = i;
      break;
    }
  }
  st.dynamic_range = p99 - p1;
  cv::Mat gx, gy, mag;
  cv::Sobel(smooth, gx, CV_32F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(smooth, gy, CV_32F, 0, 1, 3, 1.0 / 8.0);
  cv::magnitude(gx, gy, mag);
  double max_grad = 0;
  cv::minMaxLoc(mag, nullptr, &max_grad);
  st.sharpness = st.dynamic_range > 0 ? max_grad / st.dynamic_range : 0.0;
}

// The detector's working image: grey, discs dark whatever the print.
cv::Mat working_gray(const cv::Mat& image, BoardPolarity polarity) {
  cv::Mat gray = to_gray8(image);
  if (polarity == BoardPolarity::light_on_dark) gray = 255 - gray;
  return gray;
}

void smooth_into(const cv::Mat& gray, cv::Mat& smooth) {
  cv::GaussianBlur(gray, smooth, cv::Size(5, 5), 1.0);
}

// Canny edges (section 3.2) as support: the fraction of a blob's outline pixels within a pixel
// of a Canny edge. Real outlines lie on intensity edges; blobs the normalization invents in
// flat, noisy regions do not. `edges` is the Canny map of the image region `region`.
double edge_support(const cv::Mat& edges, const cv::Rect& region,
                    const std::vector<cv::Point>& outline) {
  // An outline pixel is supported when an edge lies in its 3 x 3 neighbourhood (a dilation of
  // the edge map, read at the outline only).
  int on_edge = 0;
  for (const cv::Point& p : outline) {
    const cv::Point q = p - region.tl();
    bool hit = false;
    for (int y = std::max(0, q.y - 1); y <= std::min(edges.rows - 1, q.y + 1) && !hit; ++y) {
      const uchar* row = edges.ptr<uchar>(y);
      for (int x = std::max(0, q.x - 1); x <= std::min(edges.cols - 1, q.x + 1); ++x)
        hit = hit || row[x] != 0;
    }
    on_edge += hit;
  }
  return static_cast<double>(on_edge) / static_cast<double>(outline.size());
}

}  // namespace

cv::Mat to_gray8(const cv::Mat& image) {
  if (image.empty()) throw std::invalid_argument("image: is empty");
  if (image.depth() != CV_8U)
    throw std::invalid_argument("image: must be 8-bit (grey, BGR or BGRA)");
  cv::Mat gray;
  switch (image.channels()) {
    case 1:
      return image;
    case 3:
      cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
      return gray;
    case 4:
      cv::cvtColor(image, gray, cv::COLOR_BGRA2GRAY);
      return gray;
    default:
      throw std::invalid_argument("image: must have 1, 3 or 4 channels");
  }
}

void measure_image_quality(const cv::Mat& image, BoardPolarity polarity,
                           CircleDetectionStats& stats) {
  cv::Mat smooth;
  smooth_into(working_gray(image, polarity), smooth);
  image_quality(smooth, stats);
}

std::vector<CircleCandidate> detect_circles(const cv::Mat& image,
                                            const CircleDetectionOptions& options,
                                            CircleDetectionStats* stats) {
  // Work on dark discs on a light ground whatever the print.
  const cv::Mat gray = working_gray(image, options.polarity);
  CircleDetectionStats st;
  // Full-image buffers kept per thread: fresh ones every frame cost page faults whenever the
  // allocator has returned the last frame's to the system (several ms per frame measured).
  thread_local cv::Mat smooth, coarse, coarse_mean, threshold, dark;
  smooth_into(gray, smooth);
  // Uneven illumination: compare every pixel with a large-window background mean instead of one
  // global threshold. The window spans a quarter of the image, much larger than any circle.
  const int win = std::max(31, (std::min(gray.cols, gray.rows) / 4) | 1);
  // The mean of so large a window varies slowly: it is taken on the image subsampled by
  // kMeanStep (bilinear, of the already smoothed image) with the window shrunk alike, and the
  // threshold interpolated back bilinearly, at a fraction of a full-resolution box filter.
  constexpr int kMeanStep = 4;
  if (std::min(gray.cols, gray.rows) >= 16 * kMeanStep) {
    cv::resize(
        smooth, coarse,
        cv::Size((gray.cols + kMeanStep - 1) / kMeanStep, (gray.rows + kMeanStep - 1) / kMeanStep),
        0, 0, cv::INTER_LINEAR);
    const int coarse_win = (win / kMeanStep) | 1;
    cv::blur(coarse, coarse_mean, cv::Size(coarse_win, coarse_win), cv::Point(-1, -1),
             cv::BORDER_REPLICATE);
    coarse_mean.convertTo(coarse, CV_8U, 0.85, -3.0);
    cv::resize(coarse, threshold, gray.size(), 0, 0, cv::INTER_LINEAR);
  } else {
    cv::blur(smooth, coarse_mean, cv::Size(win, win), cv::Point(-1, -1), cv::BORDER_REPLICATE);
    coarse_mean.convertTo(threshold, CV_8U, 0.85, -3.0);
  }
  cv::compare(smooth, threshold, dark, cv::CMP_LT);

  if (options.image_quality) image_quality(smooth, st);

  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;
  // Two-level hierarchy: outer outlines and their holes. The cross inside a disc is a hole of
  // that disc, so taking outer outlines only keeps the disc whole; a disc inside the light
  // board inside a dark background is still an outer outline at the top level.
  cv::findContours(dark, contours, hierarchy, cv::RETR_CCOMP, cv::CHAIN_APPROX_NONE);
  const double max_area = options.max_area_fraction * gray.total();
  // Blobs passing the shape tests, before the edge support.
  struct Blob {
    std::size_t contour;
    Ellipse ellipse;
    bool at_border;
  };
  std::vector<Blob> blobs;
  // Canny runs once, on the bounding box of the blobs' boxes grown by kEdgeMargin, not on the
  // whole image (on a board frame most of the image holds no blob). cv::Canny treats the box as
  // an isolated image (replicated border), which changes its edges only within 2 px of the
  // box's border (checked against a full-image Canny on a blurred noise image: no difference
  // from 3 px in); each outline is at least kEdgeMargin inside, and its edge chain is a closed
  // loop, so at most a weak edge linked to a strong one solely through pixels outside the box
  // could be lost.
  constexpr int kEdgeMargin = 4;
  cv::Rect region;
  for (std::size_t i = 0; i < contours.size(); ++i) {
    if (hierarchy[i][3] != -1) continue;
    const std::vector<cv::Point>& c = contours[i];
    if (c.size() < 8) continue;
    ++st.outer_contours;
    // The outline runs through boundary pixel centres; half a pixel of the blob lies outside it.
    const double area = cv::contourArea(c) + 0.5 * cv::arcLength(c, true) + 1.0;
    if (area < options.min_area_px || area > max_area) continue;
    std::vector<cv::Point> hull;
    cv::convexHull(c, hull);
    const double hull_area = cv::contourArea(hull) + 0.5 * cv::arcLength(hull, true) + 1.0;
    if (area / hull_area < options.min_convexity) continue;
    thread_local std::vector<cv::Point2f> outline;
    outline.assign(c.begin(), c.end());
    const Ellipse e = fit_ellipse(outline);
    if (!(e.b > 0.5) || e.b / e.a < options.min_axis_ratio) continue;
    // Ellipse through the boundary pixel centres; the blob is half a pixel larger all round.
    const double fill = area / (kPi * (e.a + 0.5) * (e.b + 0.5));
    if (fill < options.min_fill || fill > options.max_fill) continue;
    const cv::Rect box = cv::boundingRect(c);
    const bool at_border = box.x <= 0 || box.y <= 0 || box.x + box.width >= gray.cols ||
                           box.y + box.height >= gray.rows;
    const cv::Rect grown(box.x - kEdgeMargin, box.y - kEdgeMargin, box.width + 2 * kEdgeMargin,
                         box.height + 2 * kEdgeMargin);
    region = blobs.empty() ? grown : (region | grown);
    blobs.push_back({i, e, at_border});
  }
  region &= cv::Rect(0, 0, gray.cols, gray.rows);
  // Written into a full-size buffer kept per thread, so no new image is allocated per frame.
  thread_local cv::Mat edge_buffer;
  edge_buffer.create(gray.size(), CV_8UC1);
  cv::Mat edges = edge_buffer(region);
  if (!blobs.empty()) cv::Canny(smooth(region), edges, 15, 40);

  std::vector<CircleCandidate> out;
  for (const Blob& blob : blobs) {
    const std::vector<cv::Point>& c = contours[blob.contour];
    if (edge_support(edges, region, c) < options.min_edge_support) continue;
    Ellipse e = blob.ellipse;
    const bool at_border = blob.at_border;
    CircleCandidate cand;
    cand.contour = c;
    e.a += 0.5;  // from boundary pixel centres to the blob edge
    e.b += 0.5;
    double width = 0.0, coverage = 0.0;
    if (options.refine_edges && refine(gray, e, width, coverage)) {
      cand.refined = true;
      cand.edge_width_px = width;
    }
    if (at_border) {
      // A disc that only touches the border keeps most of its outline: accept it when the
      // sub-pixel fit saw most rays and the fitted ellipse ends within a pixel of the image.
      const double ct = std::cos(e.theta), sn = std::sin(e.theta);
      const double ext_u = std::hypot(e.a * ct, e.b * sn), ext_v = std::hypot(e.a * sn, e.b * ct);
      const bool inside = e.c.x() - ext_u > -1.5 && e.c.y() - ext_v > -1.5 &&
                          e.c.x() + ext_u < gray.cols + 0.5 && e.c.y() + ext_v < gray.rows + 0.5;
      if (!(cand.refined && coverage >= 0.5 && inside)) {
        ++st.border_blobs;
        continue;
      }
    }
    cand.center = e.c;
    cand.major_px = 2 * e.a;
    cand.minor_px = 2 * e.b;
    cand.angle_rad = e.theta;
    cand.area_px = kPi * e.a * e.b;
    out.push_back(std::move(cand));
  }
  st.candidates = static_cast<int>(out.size());
  if (stats) *stats = st;
  return out;
}

}  // namespace handeye
