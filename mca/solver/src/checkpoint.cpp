// Checkpoint file of an MCA run (checkpoint.hpp). Layout (format version 1):
//   /                 attributes format, format_version, build, scene_fingerprint,
//                     model_fingerprint, step, time_s, with_snapshots
//   /scene            u8: the scene text the fingerprint hashes (names the first differing key)
//   /automata/<field> /pairs/<field> /contacts/<field>   the arrays of state.hpp's field lists
//   /cylinders /solver /scenario /driver                   u8: state streams
//   /outputs/names    u8: stream of the staged files' names;  /outputs/<k>  u8: file k's bytes
#include "cermet/mca/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <vector>

#include "cermet/io/build_info.hpp"
#include "cermet/io/hdf5_file.hpp"
#include "cermet/io/output_file.hpp"
#include "cermet/io/summary.hpp"
#include "cermet/mca/scenario.hpp"
#include "cermet/mca/solver.hpp"
#include "cermet/mca/state_stream.hpp"

namespace cermet::mca {

namespace fs = std::filesystem;

// ------------------------------------------------------------------------------------ keys -----

void declare_checkpoint_parameters(io::ParameterSchema& s) {
  s.integer("checkpoint.every_steps", 0, 0, 2000000000L,
            "Write a checkpoint every this many steps (0: off; a SIGTERM or SIGINT always writes "
            "one before the run stops with exit 75)");
  s.real("checkpoint.every_minutes", 0.0, 0.0, 1e6, "min",
         "Write a checkpoint when this much wall time has passed since the last (0: off)");
  s.path("checkpoint.file", "",
         "Checkpoint file (HDF5), replaced atomically at each checkpoint and removed when the run "
         "completes; absent: checkpoint.h5 in the output folder",
         true);
  s.integer("checkpoint.stop_at_step", 0, 0, 2000000000L,
            "Write a checkpoint at this step and stop with exit 75, as on a signal (sessions of "
            "bounded length; 0: off)");
}

CheckpointSettings read_checkpoint_parameters(const io::Parameters& p) {
  CheckpointSettings c;
  c.every_steps = p.integer("checkpoint.every_steps");
  c.every_minutes = p.real("checkpoint.every_minutes");
  if (p.has("checkpoint.file")) {
    c.file = p.path("checkpoint.file");
    std::error_code ec;
    if (c.file.filename().empty() || fs::is_directory(c.file, ec))
      p.fail("checkpoint.file", "is a folder", "a file name (its folder is created if needed)");
  }
  c.stop_at_step = p.integer("checkpoint.stop_at_step");
  return c;
}

fs::path checkpoint_file(const CheckpointSettings& c, const fs::path& out_dir) {
  return c.file.empty() ? out_dir / "checkpoint.h5" : c.file;
}

std::string checkpoint_scene_text(const io::Parameters& p) {
  std::istringstream all(p.canonical({}));
  std::string out;
  for (std::string line; std::getline(all, line);)
    if (line.compare(0, 11, "checkpoint.") != 0) out += line + "\n";
  return out;
}

RunInterrupted::RunInterrupted(const fs::path& file, long step, const std::string& cause)
    : std::runtime_error(cause + ": checkpoint of step " + std::to_string(step) + " written to " +
                         file.string()),
      file_(file),
      step_(step) {}

// --------------------------------------------------------------------------------- signals -----

namespace {
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void on_stop_signal(int signal) { g_stop_signal = signal; }
}  // namespace

struct StopSignals::Saved {
  struct sigaction term, interrupt;
};

StopSignals::StopSignals() : saved_(new Saved) {
  g_stop_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // a second signal of the kind ends the program at once
  sigaction(SIGTERM, &sa, &saved_->term);
  sigaction(SIGINT, &sa, &saved_->interrupt);
}

StopSignals::~StopSignals() {
  sigaction(SIGTERM, &saved_->term, nullptr);
  sigaction(SIGINT, &saved_->interrupt, nullptr);
  delete saved_;
}

int StopSignals::pending() { return g_stop_signal; }

// ------------------------------------------------------------------------------ the file -------

namespace {

constexpr const char* kFormat = "cermet-mca checkpoint";
constexpr std::uint64_t kMaxElements = std::uint64_t(1) << 36;

/// The build a checkpoint is valid for: version and commit, marked when the tree was modified.
std::string build_id() {
  return io::version_string() + (io::build_info().source_modified ? " (modified tree)" : "");
}

/// FNV-1a over bytes, as 16 hex digits.
class Fingerprint {
 public:
  void add(const void* data, std::size_t size) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t k = 0; k < size; ++k) h_ = (h_ ^ p[k]) * 1099511628211ull;
  }
  template <class T>
  void add(const std::vector<T>& v) {
    add(v.data(), v.size() * sizeof(T));
  }
  std::string hex() const {
    char buf[24];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  std::uint64_t h_ = 14695981039346656037ull;
};

std::string text_fingerprint(const std::string& text) {
  Fingerprint f;
  f.add(text.data(), text.size());
  return f.hex();
}

/// The model's constants (reference lattice, materials, masses, boundary conditions, bond
/// strengths): what the scene's files (phase map, materials) made, beyond the scene text.
std::string model_fingerprint(const Model& m) {
  Fingerprint f;
  const AutomatonArrays& a = m.automata;
  for (const auto* v : {&a.ref_x, &a.ref_y, &a.mass, &a.inv_inertia, &a.shear_Pa, &a.mean_coupling,
                        &a.mean_factor, &a.prescribed_vx, &a.prescribed_vy})
    f.add(*v);
  f.add(a.material);
  f.add(a.phase);
  f.add(a.motion);
  f.add(a.group);
  f.add(a.slots);
  const PairArrays& p = m.pairs;
  f.add(p.i);
  f.add(p.j);
  f.add(p.compressive_strength_Pa);
  f.add(p.compression_tension_ratio);
  f.add(p.type);
  for (const KernelMaterial& k : m.materials)
    for (const double x : {k.youngs_modulus_Pa, k.poisson_ratio, k.density_kg_per_m3,
                           k.initial_yield_Pa, k.hardening_modulus_Pa, k.ultimate_strain})
      f.add(&x, sizeof x);
  return f.hex();
}

void stream_cylinders(StateStream& s, std::vector<RigidCylinder>& cylinders) {
  std::uint64_t n = cylinders.size();
  s.io(n);
  if (s.loading() && n != cylinders.size()) throw std::runtime_error("another number of cylinders");
  for (RigidCylinder& c : cylinders) {
    s.io(c.name);
    s.io(c.centre_x_m);
    s.io(c.centre_y_m);
    s.io(c.radius_m);
    s.io(c.velocity_x_m_per_s);
    s.io(c.velocity_y_m_per_s);
    s.io(c.law);
    s.io(c.pad_stiffness_Pa_per_m);
    s.io(c.face_length_m);
    s.io(c.patch_half_width_m);
    s.io(c.patch_stiffness_Pa);
    s.io(c.inward_x);
    s.io(c.inward_y);
    s.io(c.surface);
    s.io(c.force_x_N_per_m);
    s.io(c.force_y_N_per_m);
    s.io(c.travel_m);
    s.io(c.contact_energy_J_per_m);
    s.io(c.contacts);
    s.io(c.candidates);
    s.io(c.candidate_tau);
  }
}

std::vector<std::uint8_t> read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof())
    throw io::OutputError(io::output_message(file, "the staged file for the checkpoint"));
  return bytes;
}

void write_bytes(const fs::path& file, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  io::check_written(out, file);
}

/// Makes the file's data durable before the rename that publishes it.
void sync_path(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

CheckpointWriteReport write_checkpoint(const fs::path& file, const CheckpointIdentity& identity,
                                       Solver& solver, Scenario& scenario,
                                       const StateStream& driver, const io::StagedOutput& out) {
  const auto start = std::chrono::steady_clock::now();
  Model& m = solver.model();
  const fs::path tmp = file.parent_path() / ("." + file.filename().string() + ".writing");
  try {
    if (!file.parent_path().empty()) fs::create_directories(file.parent_path());
    io::h5::Writer w(tmp);
    w.attribute("/", "format", std::string(kFormat));
    w.attribute("/", "format_version", kCheckpointFormatVersion);
    w.attribute("/", "build", build_id());
    w.attribute("/", "scene_fingerprint", text_fingerprint(identity.scene_text));
    w.attribute("/", "model_fingerprint", model_fingerprint(m));
    w.attribute("/", "step", std::uint64_t(solver.step_count()));
    w.attribute("/", "time_s", solver.time_s());
    w.attribute("/", "with_snapshots", std::uint64_t(identity.with_snapshots ? 1 : 0));
    const auto bytes = [&](const std::string& path, const std::vector<std::uint8_t>& b) {
      w.write(path, b, {b.size()});
    };
    bytes("/scene",
          std::vector<std::uint8_t>(identity.scene_text.begin(), identity.scene_text.end()));
    for (const char* g : {"/automata", "/pairs", "/contacts", "/outputs"}) w.create_group(g);
    m.automata.for_each_field([&](const char* name, const auto& v, auto) {
      w.write(std::string("/automata/") + name, v, {v.size()});
    });
    m.pairs.for_each_field([&](const char* name, const auto& v, auto) {
      w.write(std::string("/pairs/") + name, v, {v.size()});
    });
    m.contacts.for_each_field([&](const char* name, const auto& v) {
      w.write(std::string("/contacts/") + name, v, {v.size()});
    });
    StateStream cylinders, solver_state, scenario_state;
    stream_cylinders(cylinders, m.cylinders);
    solver.checkpoint_state(solver_state);
    scenario.checkpoint_state(scenario_state);
    bytes("/cylinders", cylinders.bytes());
    bytes("/solver", solver_state.bytes());
    bytes("/scenario", scenario_state.bytes());
    bytes("/driver", driver.bytes());
    // The files staged so far (the caller flushed them): a restart puts them back.
    std::vector<std::string> names;
    for (const auto& e : fs::recursive_directory_iterator(out.staging_dir()))
      if (e.is_regular_file()) names.push_back(fs::relative(e.path(), out.staging_dir()).string());
    std::sort(names.begin(), names.end());
    for (std::size_t k = 0; k < names.size(); ++k)
      bytes("/outputs/" + std::to_string(k), read_bytes(out.staging_dir() / names[k]));
    StateStream listing;
    listing.io(names);
    bytes("/outputs/names", listing.bytes());
    w.close();
    sync_path(tmp);
    fs::rename(tmp, file);
    sync_path(file.parent_path().empty() ? fs::path(".") : file.parent_path());
  } catch (const fs::filesystem_error& e) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw io::OutputError(io::output_message(file, "the checkpoint") + ": " + e.code().message());
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  CheckpointWriteReport r;
  std::error_code ec;
  r.bytes = fs::file_size(file, ec);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

StateStream read_checkpoint(const fs::path& file, const CheckpointIdentity& identity,
                            Solver& solver, Scenario& scenario, const io::StagedOutput& out) {
  const std::string name = file.string();
  const auto refuse = [&](const std::string& why) -> void {
    throw CheckpointRefused(io::input_message(name, "--restart", why));
  };
  std::unique_ptr<io::h5::Reader> in;
  try {
    in = std::make_unique<io::h5::Reader>(file, "a checkpoint written by cermet-mca");
  } catch (const io::InputError& e) {
    throw CheckpointRefused(e.what());
  }
  const auto text = [&](const char* attribute) {
    return in->has_attribute(attribute) ? in->attribute_string(attribute, 4096) : std::string();
  };
  // Identity first, before anything is loaded.
  if (text("format") != kFormat) refuse("not a cermet-mca checkpoint");
  const std::uint64_t version = in->attribute_u64("format_version");
  if (version != kCheckpointFormatVersion)
    refuse("checkpoint format version " + std::to_string(version) + ", this program reads " +
           std::to_string(kCheckpointFormatVersion));
  if (text("build") != build_id())
    refuse("written by another build, " + text("build") + "; this is " + build_id());
  if (text("scene_fingerprint") != text_fingerprint(identity.scene_text)) {
    // The first key whose line differs.
    const auto bytes = in->read<std::uint8_t>("/scene", kMaxElements);
    std::istringstream theirs(std::string(bytes.begin(), bytes.end())), ours(identity.scene_text);
    std::string a, b;
    while (true) {
      const bool more_a = bool(std::getline(theirs, a)), more_b = bool(std::getline(ours, b));
      if (!more_a && !more_b) break;
      if (!more_a) a.clear();
      if (!more_b) b.clear();
      if (a != b) break;
    }
    refuse("written for another scene (" + (a.empty() ? "(absent)" : a) + " there, " +
           (b.empty() ? "(absent)" : b) + " here; every key but checkpoint.* must be the same)");
  }
  Model& m = solver.model();
  if (text("model_fingerprint") != model_fingerprint(m))
    refuse("written for another model (the scene's phase map or material files changed)");
  if ((in->attribute_u64("with_snapshots") != 0) != identity.with_snapshots)
    refuse(identity.with_snapshots ? "written by a run without snapshots"
                                   : "written by a run with snapshots");
  // The state; damage found here is a refusal too (the run must be rebuilt to try again).
  try {
    const auto load = [&](const std::string& path, auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      std::vector<T> data = in->read<T>(path, kMaxElements);
      if (!v.empty() && data.size() != v.size())
        in->fail(path, "holds " + std::to_string(data.size()) + " values, the model " +
                           std::to_string(v.size()));
      v = std::move(data);
    };
    m.automata.for_each_field(
        [&](const char* f, auto& v, auto) { load(std::string("/automata/") + f, v); });
    m.pairs.for_each_field(
        [&](const char* f, auto& v, auto) { load(std::string("/pairs/") + f, v); });
    m.contacts.for_each_field([&](const char* f, auto& v) {
      v.clear();  // any size: the contacts of the moment
      load(std::string("/contacts/") + f, v);
    });
    const auto stream = [&](const char* path) {
      return StateStream(in->read<std::uint8_t>(path, kMaxElements));
    };
    StateStream cylinders = stream("/cylinders"), solver_state = stream("/solver"),
                scenario_state = stream("/scenario");
    stream_cylinders(cylinders, m.cylinders);
    solver.checkpoint_state(solver_state);
    scenario.checkpoint_state(scenario_state);
    if (!cylinders.at_end() || !solver_state.at_end() || !scenario_state.at_end())
      refuse("damaged: a state stream of another length");
    StateStream listing = stream("/outputs/names");
    std::vector<std::string> names;
    listing.io(names);
    for (std::size_t k = 0; k < names.size(); ++k) {
      const fs::path rel(names[k]);
      if (rel.is_absolute() || names[k].find("..") != std::string::npos)
        refuse("damaged: staged file name " + names[k]);
      write_bytes(out.staging_dir() / rel,
                  in->read<std::uint8_t>("/outputs/" + std::to_string(k), kMaxElements));
    }
    return stream("/driver");
  } catch (const CheckpointRefused&) {
    throw;
  } catch (const io::OutputError&) {
    throw;
  } catch (const io::InputError& e) {
    throw CheckpointRefused(e.what());
  } catch (const std::runtime_error& e) {
    refuse(std::string("damaged: ") + e.what());
  }
  return StateStream();
}

}  // namespace cermet::mca
