#include "snakesim/io/output_folder.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include <fmt/format.h>

#include "snakesim/scenario/scenario.hpp"

namespace snakesim {

namespace {

namespace fs = std::filesystem;

// The name for a one-line message: control characters escaped, long names shortened.
std::string shown(const std::string& s) {
  constexpr std::size_t kShownMax = 80;
  std::string out;
  for (const unsigned char c : s.size() > kShownMax ? s.substr(0, kShownMax) : s)
    out += (c < 0x20 || c == 0x7f) ? fmt::format("\\x{:02x}", c) : std::string(1, static_cast<char>(c));
  if (s.size() > kShownMax) out += "...";
  return "'" + out + "'";
}

}  // namespace

void prepareOutputFolder(const std::string& dir, const std::string& option) {
  auto fail = [&](const std::string& what) { throw InputError(option, 0, "", what); };
  if (dir.empty()) fail("an empty folder name");
  if (dir.size() > kMaxOutputPathBytes)
    fail(fmt::format("{} is {} bytes long, more than the {} an output folder may have", shown(dir), dir.size(),
                     kMaxOutputPathBytes));
  const fs::path path(dir);
  for (const auto& part : path)
    if (part.native().size() > kMaxFileNameBytes)
      fail(fmt::format("the name {} is {} bytes long, more than the {} a file name may have", shown(part.native()),
                       part.native().size(), kMaxFileNameBytes));
  // the folders to create, outermost first
  std::vector<fs::path> created;
  std::error_code ec;
  for (fs::path p = path; !p.empty(); p = p.parent_path()) {
    const fs::file_status st = fs::status(p, ec);
    if (fs::exists(st)) {
      if (!fs::is_directory(st))
        fail(fmt::format("{} is a file, not a folder{}", shown(p.string()),
                         p == path ? "" : fmt::format(" (in {})", shown(dir))));
      break;
    }
    created.insert(created.begin(), p);
    if (p == p.parent_path()) break;
  }
  auto undo = [&] {
    for (auto it = created.rbegin(); it != created.rend(); ++it) {
      std::error_code ignored;
      fs::remove(*it, ignored);  // only removes an empty folder
    }
  };
  for (const fs::path& p : created) {
    if (!fs::create_directory(p, ec) && ec) {
      const std::string why = ec.message();
      undo();
      fail(fmt::format("cannot create the folder {}: {}", shown(p.string()), why));
    }
  }
  // probe: a file can be created, written and removed in the folder
  const std::string probe = (path / fmt::format(".snakesim-probe.{}", static_cast<long>(::getpid()))).string();
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  bool ok = fd >= 0;
  int err = ok ? 0 : errno;
  if (ok) {
    if (::write(fd, "x", 1) != 1) {
      ok = false;
      err = errno;
    }
    ::close(fd);
    ::unlink(probe.c_str());
  }
  if (!ok) {
    undo();
    fail(fmt::format("cannot write in the folder {}: {}", shown(dir), std::strerror(err)));
  }
}

}  // namespace snakesim
