// GeoTransform on PROJ's C API. One context per transform (PROJ objects are not shared between
// threads); the network is off so that every result is reproducible offline.
#include "torrt/geo/crs.hpp"

#include "torrt/core/error.hpp"
#include "torrt/core/text.hpp"

#include <proj.h>

#include <cmath>
#include <mutex>

namespace torrt {
namespace {

struct PjDeleter {
  void operator()(PJ* p) const { proj_destroy(p); }
};
struct ContextDeleter {
  void operator()(PJ_CONTEXT* c) const { proj_context_destroy(c); }
};
using PjPtr = std::unique_ptr<PJ, PjDeleter>;
using ContextPtr = std::unique_ptr<PJ_CONTEXT, ContextDeleter>;

constexpr const char* kWgs84LonLat = "EPSG:4326";
constexpr const char* kWgs84Ellipsoidal = "EPSG:4979";
constexpr const char* kWgs84Egm96 = "EPSG:4326+5773";

std::string nameOf(const PJ* obj) {
  const char* n = obj ? proj_get_name(obj) : nullptr;
  return n ? n : "";
}

// proj_trans reports a failure as HUGE_VAL (infinite) coordinates.
bool finite(const PJ_COORD& c) { return std::isfinite(c.xyzt.x) && std::isfinite(c.xyzt.y) && std::isfinite(c.xyzt.z); }

// Metres per unit of the CRS's axis `axis`; 1 when PROJ cannot say.
double axisUnitM(PJ_CONTEXT* ctx, const PJ* crs, int axis) {
  PjPtr cs(proj_crs_get_coordinate_system(ctx, crs));
  if (!cs || proj_cs_get_axis_count(ctx, cs.get()) <= axis) {
    return 1.0;
  }
  double factor = 1.0;
  if (!proj_cs_get_axis_info(ctx, cs.get(), axis, nullptr, nullptr, nullptr, &factor, nullptr, nullptr, nullptr)) {
    return 1.0;
  }
  return factor > 0.0 ? factor : 1.0;
}

// The projected CRS inside `crs` (itself, or the base of a bound CRS), or null.
PjPtr projectedPart(PJ_CONTEXT* ctx, const PJ* crs) {
  if (proj_get_type(crs) == PJ_TYPE_PROJECTED_CRS) {
    return PjPtr(proj_clone(ctx, crs));
  }
  if (proj_get_type(crs) == PJ_TYPE_BOUND_CRS) {
    PjPtr base(proj_get_source_crs(ctx, crs));
    if (base && proj_get_type(base.get()) == PJ_TYPE_PROJECTED_CRS) {
      return PjPtr(proj_clone(ctx, crs));
    }
  }
  return nullptr;
}

// The single operation from `source` to `target` that PROJ uses at `at` (source units), in
// easting/northing -> longitude/latitude order; null if there is none. `options` as in
// proj_create_crs_to_crs_from_pj.
PjPtr operationAt(PJ_CONTEXT* ctx, const PJ* source, const char* target_text, const PJ_COORD& at,
                  const char* const* options) {
  PjPtr target(proj_create(ctx, target_text));
  if (!target) {
    return nullptr;
  }
  PjPtr raw(proj_create_crs_to_crs_from_pj(ctx, source, target.get(), nullptr, options));
  if (!raw) {
    return nullptr;
  }
  PjPtr all(proj_normalize_for_visualization(ctx, raw.get()));
  if (!all || !finite(proj_trans(all.get(), PJ_FWD, at))) {
    return nullptr;
  }
  PjPtr used(proj_trans_get_last_used_operation(all.get()));
  return used ? std::move(used) : std::move(all);
}

PJ_COORD transformOrThrow(PJ* op, PJ_DIRECTION dir, const PJ_COORD& in, const char* what) {
  const PJ_COORD out = proj_trans(op, dir, in);
  if (!finite(out)) {
    throw InvalidArgument(std::string("GeoTransform: ") + what + " failed at (" + std::to_string(in.xyzt.x) + ", " +
                          std::to_string(in.xyzt.y) + "): outside the CRS's area or the operation's grids");
  }
  return out;
}

}  // namespace

struct GeoTransform::Impl {
  ContextPtr ctx{proj_context_create()};  // first member: destroyed after the operations
  PjPtr horizontal;                       // CRS units -> lon, lat [deg]
  PjPtr to_ellipsoid;                     // CRS units with height -> lon, lat, WGS84 ellipsoid height [m]
  PjPtr to_msl;                           // CRS units with height -> lon, lat, EGM96 height [m]
  double h_unit_m = 1.0;
  double v_unit_m = 1.0;
  GeoTransformReport report;
  mutable std::mutex mutex;

  PJ_COORD source(const Vec3& p_m) const {
    return proj_coord(p_m.x() / h_unit_m, p_m.y() / h_unit_m, p_m.z() / v_unit_m, 0.0);
  }
  void requireAbsolute(const char* what) const {
    if (!report.absolute_altitude) {
      throw InvalidArgument(std::string("GeoTransform::") + what + ": heights of " + report.source_crs_name +
                            " do not convert offline (" + report.vertical_note + ")");
    }
  }
  void setUpVertical(PJ* crs, const Vec3& reference_m);
};

void GeoTransform::Impl::setUpVertical(PJ* crs, const Vec3& reference_m) {
  PJ_CONTEXT* c = ctx.get();
  const PJ_TYPE type = proj_get_type(crs);
  PjPtr vertical;
  if (type == PJ_TYPE_COMPOUND_CRS) {
    vertical.reset(proj_crs_get_sub_crs(c, crs, 1));
    v_unit_m = vertical ? axisUnitM(c, vertical.get(), 0) : 1.0;
  } else {
    PjPtr cs(proj_crs_get_coordinate_system(c, crs));
    if (!cs || proj_cs_get_axis_count(c, cs.get()) < 3) {
      report.vertical_note =
          "the CRS has no vertical datum, so map heights are not tied to the WGS84 "
          "ellipsoid or to mean sea level: altitudes are relative to home";
      return;
    }
    v_unit_m = axisUnitM(c, crs, 2);
  }
  const char* const no_ballpark[] = {"ALLOW_BALLPARK=NO", nullptr};
  const PJ_COORD at = source(reference_m);
  PjPtr ell = operationAt(c, crs, kWgs84Ellipsoidal, at, no_ballpark);
  PjPtr msl = operationAt(c, crs, kWgs84Egm96, at, no_ballpark);
  const bool ballpark = (ell && proj_coordoperation_has_ballpark_transformation(c, ell.get())) ||
                        (msl && proj_coordoperation_has_ballpark_transformation(c, msl.get()));
  const std::string vname = "'" + (vertical ? nameOf(vertical.get()) : nameOf(crs)) + "'";
  if (!ell || !msl || ballpark) {
    report.vertical_note = "no offline transformation without a ballpark step from the heights of " + vname +
                           " to WGS84 ellipsoid and EGM96 heights (a geoid grid it needs is not "
                           "installed): altitudes are relative to home";
    return;
  }
  to_ellipsoid = std::move(ell);
  to_msl = std::move(msl);
  report.absolute_altitude = true;
  report.vertical_operation = nameOf(to_msl.get());
  report.vertical_accuracy_m = proj_coordoperation_get_accuracy(c, to_msl.get());
  report.ellipsoid_operation = nameOf(to_ellipsoid.get());
  report.ellipsoid_accuracy_m = proj_coordoperation_get_accuracy(c, to_ellipsoid.get());
  report.vertical_note = "the heights of " + vname +
                         " convert offline to EGM96 (mean sea level) and WGS84 "
                         "ellipsoid heights";
}

GeoTransform::GeoTransform(const std::string& crs_text, const Vec3& reference_m) : impl_(std::make_unique<Impl>()) {
  Impl& im = *impl_;
  PJ_CONTEXT* c = im.ctx.get();
  if (!c) {
    throw InvalidArgument("GeoTransform: cannot create a PROJ context");
  }
  proj_log_level(c, PJ_LOG_NONE);
  proj_context_set_enable_network(c, 0);
  im.report.source_crs = crs_text;
  const std::string shown = printableExcerpt(crs_text, 60);
  PjPtr crs(proj_create(c, crs_text.c_str()));
  if (!crs || !proj_is_crs(crs.get())) {
    throw InvalidArgument("GeoTransform: PROJ does not know the CRS '" + shown + "'");
  }
  im.report.source_crs_name = nameOf(crs.get());
  PjPtr horizontal_crs(proj_get_type(crs.get()) == PJ_TYPE_COMPOUND_CRS ? proj_crs_get_sub_crs(c, crs.get(), 0)
                                                                        : proj_clone(c, crs.get()));
  PjPtr projected = horizontal_crs ? projectedPart(c, horizontal_crs.get()) : nullptr;
  if (!projected) {
    throw InvalidArgument("GeoTransform: the CRS '" + shown +
                          "' is not projected (map coordinates must be eastings and northings)");
  }
  PjPtr base(proj_get_type(projected.get()) == PJ_TYPE_BOUND_CRS ? proj_get_source_crs(c, projected.get())
                                                                 : proj_clone(c, projected.get()));
  im.h_unit_m = axisUnitM(c, base.get(), 0);
  im.report.crs_unit_m = im.h_unit_m;

  im.horizontal = operationAt(c, projected.get(), kWgs84LonLat, im.source(reference_m), nullptr);
  if (!im.horizontal) {
    throw InvalidArgument("GeoTransform: no operation from '" + shown + "' to WGS84 at the reference point " +
                          formatVec(reference_m));
  }
  im.report.horizontal_operation = nameOf(im.horizontal.get());
  const char* def = proj_as_proj_string(c, im.horizontal.get(), PJ_PROJ_5, nullptr);
  im.report.horizontal_definition = def ? def : "";
  im.report.horizontal_accuracy_m = proj_coordoperation_get_accuracy(c, im.horizontal.get());
  im.report.horizontal_ballpark = proj_coordoperation_has_ballpark_transformation(c, im.horizontal.get()) != 0;
  im.setUpVertical(crs.get(), reference_m);
}

GeoTransform::~GeoTransform() = default;
GeoTransform::GeoTransform(GeoTransform&&) noexcept = default;
GeoTransform& GeoTransform::operator=(GeoTransform&&) noexcept = default;

const GeoTransformReport& GeoTransform::report() const { return impl_->report; }
bool GeoTransform::hasAbsoluteAltitude() const { return impl_->report.absolute_altitude; }

LonLat GeoTransform::toLonLat(const Vec3& p_m) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const PJ_COORD out =
      transformOrThrow(impl_->horizontal.get(), PJ_FWD, impl_->source(Vec3(p_m.x(), p_m.y(), 0.0)), "toLonLat");
  return LonLat{out.lp.lam, out.lp.phi};
}

Vec3 GeoTransform::fromLonLat(const LonLat& ll, double z_map_m) const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const PJ_COORD out =
      transformOrThrow(impl_->horizontal.get(), PJ_INV, proj_coord(ll.lon_deg, ll.lat_deg, 0.0, 0.0), "fromLonLat");
  return Vec3(out.xyzt.x * impl_->h_unit_m, out.xyzt.y * impl_->h_unit_m, z_map_m);
}

double GeoTransform::ellipsoidHeight(const Vec3& p_m) const {
  impl_->requireAbsolute("ellipsoidHeight");
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return transformOrThrow(impl_->to_ellipsoid.get(), PJ_FWD, impl_->source(p_m), "ellipsoidHeight").xyzt.z;
}

double GeoTransform::mslHeight(const Vec3& p_m) const {
  impl_->requireAbsolute("mslHeight");
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return transformOrThrow(impl_->to_msl.get(), PJ_FWD, impl_->source(p_m), "mslHeight").xyzt.z;
}

Vec3 GeoTransform::fromLonLatMsl(const LonLat& ll, double msl_m) const {
  impl_->requireAbsolute("fromLonLatMsl");
  const Vec3 horizontal = fromLonLat(ll, 0.0);
  std::lock_guard<std::mutex> lock(impl_->mutex);
  const PJ_COORD out =
      transformOrThrow(impl_->to_msl.get(), PJ_INV, proj_coord(ll.lon_deg, ll.lat_deg, msl_m, 0.0), "fromLonLatMsl");
  return Vec3(horizontal.x(), horizontal.y(), out.xyzt.z * impl_->v_unit_m);
}

}  // namespace torrt
