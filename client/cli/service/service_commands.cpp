// The service subcommands of acsmesh (built with ACSMESH_BUILD_SERVER): `session
// create|get|set|close|list`, `upload`, `build-acs`, `sources add`, `query`, `export-acs`,
// `download` and `health`, each one call of the acsmesh.v1.Remesher service through the client
// library. Replies print as JSON (proto field names); RPC failures print
// "acsmesh: error: CODE: message" and exit 1.
#include <google/protobuf/util/json_util.h>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "acsmesh/input_error.hpp"
#include "acsmesh_client.hpp"
#include "commands.hpp"

namespace acsmesh::cli {

namespace {

struct Connection {
  std::string server = "127.0.0.1:50051";
  std::string token_file;
  std::string tls_ca, tls_cert, tls_key;
  double deadline = 120.0;

  client::Client connect() const {
    client::ClientOptions o;
    o.target = server;
    o.tls_ca = tls_ca;
    o.tls_cert = tls_cert;
    o.tls_key = tls_key;
    o.deadline_seconds = deadline;
    if (!token_file.empty()) {
      std::ifstream in(token_file);
      if (!in || !(in >> o.token)) {
        throw InputError(InputError::Kind::kIo, token_file, "", "cannot read a token from the file");
      }
    }
    return client::Client(o);
  }
};

void add_connection(CLI::App* cmd, Connection& c) {
  cmd->add_option("--server", c.server, "Service address host:port")
      ->envname("ACSMESH_SERVER")
      ->capture_default_str();
  cmd->add_option("--token-file", c.token_file, "File holding the bearer token")
      ->envname("ACSMESH_TOKEN_FILE");
  cmd->add_option("--tls-ca", c.tls_ca, "CA of the server certificate (PEM): use TLS");
  cmd->add_option("--tls-cert", c.tls_cert, "Client certificate (PEM) for mTLS");
  cmd->add_option("--tls-key", c.tls_key, "Client key (PEM) for mTLS");
  cmd->add_option("--deadline", c.deadline, "Seconds per call")->capture_default_str();
}

void print(const google::protobuf::Message& m) {
  google::protobuf::util::JsonPrintOptions o;
  o.add_whitespace = true;
  o.always_print_primitive_fields = true;
  o.preserve_proto_field_names = true;
  std::string s;
  (void)google::protobuf::util::MessageToJsonString(m, &s, o);
  std::fputs(s.c_str(), stdout);
}

std::string read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(InputError::Kind::kIo, path, "", "cannot open the file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  if (!out || !out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()))) {
    throw InputError(InputError::Kind::kIo, path, "", "cannot write the file");
  }
}

// Numbers of a text file ('-' = stdin), `per` to a line, '#' to the line end a comment. nan and
// inf are read as numbers so that the server (not this parser) judges them. std::from_chars
// (no locale, no allocation): istringstream and strtod were a third of a 1 M-point query.
std::vector<double> read_numbers(const std::string& path, std::size_t per) {
  const std::string text =
      path == "-" ? std::string(std::istreambuf_iterator<char>(std::cin), {}) : read_bytes(path);
  constexpr std::string_view kBlanks = " \t\r\f\v";
  std::vector<double> out;
  std::string_view rest(text);
  for (std::size_t line_no = 1; !rest.empty(); ++line_no) {
    const std::size_t eol = std::min(rest.find('\n'), rest.size());
    std::string_view line = rest.substr(0, eol);
    rest.remove_prefix(std::min(eol + 1, rest.size()));
    std::size_t count = 0;
    for (std::size_t b = line.find_first_not_of(kBlanks); b != std::string_view::npos;
         b = line.find_first_not_of(kBlanks)) {
      line.remove_prefix(b);
      const std::string_view w = line.substr(0, std::min(line.find_first_of(kBlanks), line.size()));
      line.remove_prefix(w.size());
      if (w.front() == '#') break;
      // from_chars rejects a leading '+' ("+-1" stays for strtod to reject).
      const bool plus = w.size() > 1 && w[0] == '+' && w[1] != '-' && w[1] != '+';
      const char* first = w.data() + (plus ? 1 : 0);
      const char* last = w.data() + w.size();
      double v = 0.0;
      const auto [end, ec] = std::from_chars(first, last, v);
      if (ec != std::errc() || end != last) {
        // What from_chars does not take (hex floats; magnitudes past a double, ±inf or 0 for
        // strtod), strtod reads as it did before.
        const std::string word(w);
        char* stop = nullptr;
        v = std::strtod(word.c_str(), &stop);
        if (stop == word.c_str() || *stop != '\0') {
          throw InputError(InputError::Kind::kMalformed, path, "line " + std::to_string(line_no),
                           "'" + word.substr(0, 40) + "' is not a number");
        }
      }
      out.push_back(v);
      ++count;
    }
    if (count != 0 && count != per) {
      throw InputError(InputError::Kind::kMalformed, path, "line " + std::to_string(line_no),
                       "expected " + std::to_string(per) + " numbers, got " + std::to_string(count));
    }
  }
  return out;
}

v1::MeshFormat mesh_format(const std::string& name) {
  if (name == "drc" || name == "draco") return v1::MESH_FORMAT_DRACO;
  if (name == "obj") return v1::MESH_FORMAT_OBJ;
  if (name == "ply") return v1::MESH_FORMAT_PLY;
  if (name == "off") return v1::MESH_FORMAT_OFF;
  if (name == "stl") return v1::MESH_FORMAT_STL;
  return v1::MESH_FORMAT_UNSPECIFIED;
}

v1::BuildMethod build_method(const std::string& m) {
  return m == "int" ? v1::BUILD_METHOD_INTERSECTION
                    : m == "ave" ? v1::BUILD_METHOD_AVERAGE : v1::BUILD_METHOD_UNSPECIFIED;
}

v1::ReuseMode reuse_mode(const std::string& r) {
  return r == "0"     ? v1::REUSE_MODE_FACE_ONLY
         : r == "01"  ? v1::REUSE_MODE_FIRST_RING
         : r == "012" ? v1::REUSE_MODE_TWO_RINGS
                      : v1::REUSE_MODE_UNSPECIFIED;
}

// Parameter options shared by `session create` and `session set`; `set` sends only those given.
struct ParameterArgs {
  v1::SessionParameters p;
  std::string method, reuse;
  std::vector<std::pair<std::string, CLI::Option*>> options;
  double h_min = 0, h_max = 0, curvature_ratio = 0, max_anisotropy = 0, gradation = 0, chord = 0;

  void add(CLI::App* cmd) {
    options = {{"h_min", cmd->add_option("--h-min", h_min, "Smallest edge length (0 = 1e-4 D)")},
               {"h_max", cmd->add_option("--h-max", h_max, "Largest edge length (0 = 0.5 D)")},
               {"curvature_ratio", cmd->add_option("--curvature-ratio", curvature_ratio, "γc")},
               {"max_anisotropy", cmd->add_option("--max-anisotropy", max_anisotropy, "γa")},
               {"gradation", cmd->add_option("--gradation", gradation, "β")},
               {"chord_tolerance", cmd->add_option("--chord-tolerance", chord, "Largest sagitta")},
               {"method", cmd->add_option("--method", method, "int or ave")
                              ->check(CLI::IsMember({"int", "ave"}))},
               {"reuse", cmd->add_option("--reuse", reuse, "0, 01 or 012")
                             ->check(CLI::IsMember({"0", "01", "012"}))}};
  }
  v1::SessionParameters parameters() const {
    v1::SessionParameters out;
    out.set_h_min(h_min);
    out.set_h_max(h_max);
    out.set_curvature_ratio(curvature_ratio);
    out.set_max_anisotropy(max_anisotropy);
    out.set_gradation(gradation);
    out.set_chord_tolerance(chord);
    out.set_method(build_method(method));
    out.set_reuse(reuse_mode(reuse));
    return out;
  }
  std::vector<std::string> given() const {
    std::vector<std::string> out;
    for (const auto& [path, opt] : options) {
      if (opt->count() > 0) out.push_back(path);
    }
    return out;
  }
};

// Runs f, turning RPC errors into a message and exit code 1.
template <class F>
auto guarded(int& exit_code, F f) {
  return [&exit_code, f] {
    try {
      f();
      exit_code = 0;
    } catch (const client::RpcError& e) {
      std::fprintf(stderr, "acsmesh: error: %s\n", e.what());
      exit_code = 1;
    }
  };
}

}  // namespace

void register_service_commands(CLI::App& app, int& exit_code) {
  auto conn = std::make_shared<Connection>();

  // session create|get|set|close|list
  CLI::App* session = app.add_subcommand("session", "Manage service sessions");
  session->require_subcommand(1);
  {
    auto args = std::make_shared<ParameterArgs>();
    auto id_only = std::make_shared<bool>(false);
    CLI::App* c = session->add_subcommand("create", "Create a session (prints it as JSON)");
    add_connection(c, *conn);
    args->add(c);
    c->add_flag("--id-only", *id_only, "Print only the session id");
    c->callback(guarded(exit_code, [conn, args, id_only] {
      v1::Session s = conn->connect().create_session(args->parameters());
      if (*id_only) {
        std::printf("%s\n", s.id().c_str());
      } else {
        print(s);
      }
    }));
  }
  {
    auto id = std::make_shared<std::string>();
    CLI::App* c = session->add_subcommand("get", "Print a session's state as JSON");
    add_connection(c, *conn);
    c->add_option("id", *id, "Session id")->required();
    c->callback(guarded(exit_code, [conn, id] { print(conn->connect().get_session(*id)); }));
  }
  {
    auto id = std::make_shared<std::string>();
    auto args = std::make_shared<ParameterArgs>();
    CLI::App* c = session->add_subcommand("set", "Change the given parameters (SetParameters)");
    add_connection(c, *conn);
    c->add_option("id", *id, "Session id")->required();
    args->add(c);
    c->callback(guarded(exit_code, [conn, id, args] {
      print(conn->connect().set_parameters(*id, args->parameters(), args->given()));
    }));
  }
  {
    auto id = std::make_shared<std::string>();
    CLI::App* c = session->add_subcommand("close", "Close a session");
    add_connection(c, *conn);
    c->add_option("id", *id, "Session id")->required();
    c->callback(guarded(exit_code, [conn, id] { print(conn->connect().close_session(*id)); }));
  }
  {
    CLI::App* c = session->add_subcommand("list", "List the caller's sessions as JSON");
    add_connection(c, *conn);
    c->callback(guarded(exit_code, [conn] { print(conn->connect().list_sessions()); }));
  }

  // upload ID FILE
  {
    struct Args {
      std::string id, file, format;
      std::size_t chunk = 64 << 10;
      std::uint64_t declared_size = 0;
      std::string crc;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("upload", "Upload a mesh file into a session (UploadMesh)");
    add_connection(c, *conn);
    c->add_option("id", a->id, "Session id")->required();
    c->add_option("file", a->file, "Mesh file (Draco, OBJ, PLY, OFF, STL)")->required();
    c->add_option("--format", a->format, "drc, obj, ply, off or stl (default: from the content)");
    c->add_option("--chunk-size", a->chunk, "Bytes per message (the server allows 1 MiB)")
        ->capture_default_str();
    c->add_option("--declared-size", a->declared_size, "Testing: declare this total size instead");
    c->add_option("--crc32", a->crc, "Testing: declare this CRC-32 (hex) instead");
    c->callback(guarded(exit_code, [conn, a] {
      client::UploadOptions o;
      o.format = mesh_format(a->format);
      o.chunk_bytes = a->chunk;
      o.file_name = a->file;
      if (a->declared_size > 0) o.declared_size = a->declared_size;
      if (!a->crc.empty()) o.declared_crc32 = static_cast<std::uint32_t>(std::stoul(a->crc, nullptr, 16));
      print(conn->connect().upload_mesh(a->id, read_bytes(a->file), o));
    }));
  }

  // build-acs ID
  {
    auto id = std::make_shared<std::string>();
    auto method = std::make_shared<std::string>();
    auto reuse = std::make_shared<std::string>();
    CLI::App* c = app.add_subcommand("build-acs", "Build a session's control space (BuildControlSpace)");
    add_connection(c, *conn);
    c->add_option("id", *id, "Session id")->required();
    c->add_option("--method", *method, "int or ave (default: the session's)")
        ->check(CLI::IsMember({"int", "ave"}));
    c->add_option("--reuse", *reuse, "0, 01 or 012 (default: the session's)")
        ->check(CLI::IsMember({"0", "01", "012"}));
    c->callback(guarded(exit_code, [conn, id, method, reuse] {
      print(conn->connect().build_control_space(*id, build_method(*method), reuse_mode(*reuse)));
    }));
  }

  // sources add ID FILE
  {
    CLI::App* sources = app.add_subcommand("sources", "Metric sources of a session");
    sources->require_subcommand(1);
    struct Args {
      std::string id, file, form = "tensor";
      bool no_smoothing = false;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = sources->add_subcommand(
        "add", "Intersect user sources into the control space (AddMetricSources)");
    add_connection(c, *conn);
    c->add_option("id", a->id, "Session id")->required();
    c->add_option("file", a->file,
                  "Text file ('-' = stdin): per line x y z and T11 T12 T13 T22 T23 T33 (tensor) "
                  "or h1 h2 h3 and three unit directions (frame)")
        ->required();
    c->add_option("--form", a->form, "tensor or frame")
        ->check(CLI::IsMember({"tensor", "frame"}))
        ->capture_default_str();
    c->add_flag("--no-smoothing", a->no_smoothing, "Intersect only, no local gradation");
    c->callback(guarded(exit_code, [conn, a] {
      const bool tensor = a->form == "tensor";
      const std::size_t per = tensor ? 9 : 15;
      const std::vector<double> v = read_numbers(a->file, per);
      v1::MetricSources s;
      for (std::size_t i = 0; i + per <= v.size(); i += per) {
        for (std::size_t k = 0; k < 3; ++k) s.add_points(v[i + k]);
        if (tensor) {
          for (std::size_t k = 3; k < 9; ++k) s.add_tensors(v[i + k]);
        } else {
          for (std::size_t k = 3; k < 6; ++k) s.add_sizes(v[i + k]);
          for (std::size_t k = 6; k < 15; ++k) s.add_directions(v[i + k]);
        }
      }
      print(conn->connect().add_metric_sources(a->id, s, a->no_smoothing));
    }));
  }

  // query ID FILE
  {
    struct Args {
      std::string id, file, output;
      bool frames = false, json = false;
      std::size_t batch = 65536;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("query", "Metric of a session's control space at points (QueryMetric)");
    add_connection(c, *conn);
    c->add_option("id", a->id, "Session id")->required();
    c->add_option("file", a->file, "Text file ('-' = stdin) of points, x y z per line")->required();
    c->add_flag("--frames", a->frames, "Also print sizes and directions");
    c->add_flag("--json", a->json, "Print the reply as JSON");
    c->add_option("--batch", a->batch, "Points per call")->capture_default_str();
    c->add_option("-o,--output", a->output, "Write the lines to this file instead of stdout");
    c->callback(guarded(exit_code, [conn, a] {
      const std::vector<double> p = read_numbers(a->file, 3);
      const v1::QueryMetricResponse r = conn->connect().query_metric(a->id, p, a->frames, a->batch);
      if (a->json) return print(r);
      const std::string target = a->output.empty() ? "stdout" : a->output;
      std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(
          a->output.empty() ? nullptr : std::fopen(a->output.c_str(), "w"), &std::fclose);
      if (!a->output.empty() && !file) {
        throw InputError(InputError::Kind::kIo, target, "", "cannot write");
      }
      std::FILE* out = file ? file.get() : stdout;
      // fmt's shortest round-trip digits into a buffer written in pieces: printf's %.17g was
      // most of a 1 M-point query's time on the client.
      fmt::memory_buffer text;
      auto line = std::back_inserter(text);
      auto flush = [&] {
        if (std::fwrite(text.data(), 1, text.size(), out) != text.size()) {
          throw InputError(InputError::Kind::kIo, target, "", "cannot write");
        }
        text.clear();
      };
      const int n = r.tensors_size() / 6;
      for (int i = 0; i < n; ++i) {
        fmt::format_to(line, "{}", r.tensors(6 * i));
        for (int k = 1; k < 6; ++k) fmt::format_to(line, " {}", r.tensors(6 * i + k));
        if (a->frames) {
          for (int k = 0; k < 3; ++k) fmt::format_to(line, " {}", r.sizes(3 * i + k));
          for (int k = 0; k < 9; ++k) fmt::format_to(line, " {}", r.directions(9 * i + k));
        }
        text.push_back('\n');
        if (text.size() >= (1u << 20)) flush();
      }
      flush();
      if (std::fflush(out) != 0 || (file && std::fclose(file.release()) != 0)) {
        throw InputError(InputError::Kind::kIo, target, "", "cannot write");
      }
    }));
  }

  // export-acs ID -o FILE
  {
    auto id = std::make_shared<std::string>();
    auto output = std::make_shared<std::string>();
    auto vtk = std::make_shared<bool>(false);
    CLI::App* c = app.add_subcommand("export-acs", "Save a session's control space (ExportControlSpace)");
    add_connection(c, *conn);
    c->add_option("id", *id, "Session id")->required();
    c->add_option("-o,--output", *output, "Output file (.acs, or .vtu with --vtk)")->required();
    c->add_flag("--vtk", *vtk, "VTK UnstructuredGrid instead of the binary format");
    c->callback(guarded(exit_code, [conn, id, output, vtk] {
      const std::string b = conn->connect().export_control_space(
          *id, *vtk ? v1::CONTROL_SPACE_FORMAT_VTK : v1::CONTROL_SPACE_FORMAT_BINARY);
      write_bytes(*output, b);
      std::printf("wrote %zu bytes to %s\n", b.size(), output->c_str());
    }));
  }

  // download ID -o FILE
  {
    struct Args {
      std::string id, output, format = "drc";
      bool result = false;
      int bits = 0;
    };
    auto a = std::make_shared<Args>();
    CLI::App* c = app.add_subcommand("download", "Save a session's input or result mesh (DownloadMesh)");
    add_connection(c, *conn);
    c->add_option("id", a->id, "Session id")->required();
    c->add_option("-o,--output", a->output, "Output file")->required();
    c->add_option("--format", a->format, "drc, obj, ply, off or stl")
        ->check(CLI::IsMember({"drc", "obj", "ply", "off", "stl"}))
        ->capture_default_str();
    c->add_flag("--result", a->result, "The latest Remesh result instead of the input");
    c->add_option("--position-bits", a->bits, "Draco position quantization (0 = lossless)");
    c->callback(guarded(exit_code, [conn, a] {
      const std::string b = conn->connect().download_mesh(
          a->id, a->result ? v1::MESH_KIND_RESULT : v1::MESH_KIND_INPUT, mesh_format(a->format),
          a->bits);
      write_bytes(a->output, b);
      std::printf("wrote %zu bytes to %s\n", b.size(), a->output.c_str());
    }));
  }

  // health
  {
    auto service = std::make_shared<std::string>();
    CLI::App* c = app.add_subcommand("health", "grpc.health.v1 status of the server");
    add_connection(c, *conn);
    c->add_option("--service", *service, "Service name ('' = the whole server)");
    c->callback([conn, service, &exit_code] {
      try {
        const int s = conn->connect().health(*service);
        std::printf("%s\n", s == 1 ? "SERVING" : s == 2 ? "NOT_SERVING" : "UNKNOWN");
        exit_code = s == 1 ? 0 : 4;
      } catch (const client::RpcError& e) {
        std::fprintf(stderr, "acsmesh: error: %s\n", e.what());
        exit_code = 1;
      }
    });
  }
}

}  // namespace acsmesh::cli
