#include "anvil/parallel/partition.hpp"

#include <fmt/format.h>

#include <stdexcept>

#if ANVIL_WITH_MPI
#include <mpi.h>
#include <zoltan.h>
#endif

namespace anvil::parallel {

#if ANVIL_WITH_MPI
namespace {

struct Points {
  std::span<const double> xyz;
  std::span<const std::uint32_t> gid;
  std::span<const float> weight;
};

int count(void* data, int* ierr) {
  *ierr = ZOLTAN_OK;
  return static_cast<int>(static_cast<Points*>(data)->gid.size());
}

void list(void* data, int, int, ZOLTAN_ID_PTR gids, ZOLTAN_ID_PTR lids, int wdim, float* weights, int* ierr) {
  const auto& pts = *static_cast<Points*>(data);
  for (std::size_t i = 0; i < pts.gid.size(); ++i) {
    gids[i] = pts.gid[i];
    lids[i] = static_cast<ZOLTAN_ID_TYPE>(i);
    if (wdim == 1) weights[i] = pts.weight[i];
  }
  *ierr = ZOLTAN_OK;
}

int dimensions(void*, int* ierr) {
  *ierr = ZOLTAN_OK;
  return 3;
}

void coordinates(void* data, int, int, int n, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR lids, int dim, double* out, int* ierr) {
  const auto& pts = *static_cast<Points*>(data);
  for (int k = 0; k < n; ++k)
    for (int d = 0; d < dim; ++d) out[k * dim + d] = pts.xyz[3 * lids[k] + static_cast<std::size_t>(d)];
  *ierr = ZOLTAN_OK;
}

// Zoltan's handle, destroyed on every path out.
struct Handle {
  Zoltan_Struct* zz;
  explicit Handle(MPI_Comm comm) : zz(Zoltan_Create(comm)) {
    if (!zz) throw std::runtime_error("partition: Zoltan_Create failed");
  }
  ~Handle() { Zoltan_Destroy(&zz); }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  void set(const char* name, const char* value) {
    if (Zoltan_Set_Param(zz, name, value) != ZOLTAN_OK)
      throw std::logic_error(fmt::format("partition: Zoltan refused {} = {}", name, value));
  }
};

}  // namespace
#endif

std::vector<int> partition([[maybe_unused]] const Comm& comm, std::span<const double> xyz,
                           std::span<const std::uint32_t> gid, [[maybe_unused]] std::span<const float> weight) {
  if (xyz.size() != 3 * gid.size()) throw std::logic_error("partition: three coordinates per point");
  if (!weight.empty() && weight.size() != gid.size()) throw std::logic_error("partition: one weight per point");
  std::vector<int> owner(gid.size(), comm.rank());
  if (!comm.distributed()) return owner;
#if ANVIL_WITH_MPI
  static const bool initialised = [] {
    float version = 0;
    return Zoltan_Initialize(0, nullptr, &version) == ZOLTAN_OK;
  }();
  if (!initialised) throw std::runtime_error("partition: Zoltan_Initialize failed");
  Handle h(static_cast<MPI_Comm>(comm.native()));
  h.set("DEBUG_LEVEL", "0");
  h.set("LB_METHOD", "RCB");
  h.set("LB_APPROACH", "PARTITION");
  h.set("NUM_GID_ENTRIES", "1");
  h.set("NUM_LID_ENTRIES", "1");
  // Weighted or not on every rank alike (a rank without points passes none either way).
  const bool weighted = comm.any(!weight.empty());
  h.set("OBJ_WEIGHT_DIM", weighted ? "1" : "0");
  h.set("RETURN_LISTS", "EXPORT");
  h.set("RCB_RECTILINEAR_BLOCKS", "1");
  h.set("REMAP", "0");  // part r is rank r, not a relabelling that depends on where points start
  h.set("KEEP_CUTS", "0");
  Points pts{xyz, gid, weight};
  Zoltan_Set_Num_Obj_Fn(h.zz, count, &pts);
  Zoltan_Set_Obj_List_Fn(h.zz, list, &pts);
  Zoltan_Set_Num_Geom_Fn(h.zz, dimensions, &pts);
  Zoltan_Set_Geom_Multi_Fn(h.zz, coordinates, &pts);
  int changes = 0, gid_entries = 0, lid_entries = 0, imports = 0, exports = 0;
  ZOLTAN_ID_PTR import_gid = nullptr, import_lid = nullptr, export_gid = nullptr, export_lid = nullptr;
  int *import_proc = nullptr, *import_part = nullptr, *export_proc = nullptr, *export_part = nullptr;
  const int rc = Zoltan_LB_Partition(h.zz, &changes, &gid_entries, &lid_entries, &imports, &import_gid,
                                     &import_lid, &import_proc, &import_part, &exports, &export_gid,
                                     &export_lid, &export_proc, &export_part);
  if (rc != ZOLTAN_OK) {
    Zoltan_LB_Free_Part(&import_gid, &import_lid, &import_proc, &import_part);
    Zoltan_LB_Free_Part(&export_gid, &export_lid, &export_proc, &export_part);
    throw std::runtime_error(fmt::format("partition: Zoltan_LB_Partition failed ({})", rc));
  }
  for (int k = 0; k < exports; ++k) owner[export_lid[k]] = export_part[k];
  Zoltan_LB_Free_Part(&import_gid, &import_lid, &import_proc, &import_part);
  Zoltan_LB_Free_Part(&export_gid, &export_lid, &export_proc, &export_part);
#endif
  return owner;
}

}  // namespace anvil::parallel
