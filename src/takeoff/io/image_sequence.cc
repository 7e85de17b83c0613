#include "takeoff/io/image_sequence.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <optional>
#include <system_error>
#include <utility>

#include "takeoff/core/error.h"

namespace takeoff::io::internal {
namespace fs = std::filesystem;
namespace {

constexpr const char* kImageExtensions[] = {".png", ".jpg",  ".jpeg", ".bmp", ".tif",
                                            ".tiff", ".webp", ".pgm",  ".ppm", ".pnm"};

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

bool IsImageName(const std::string& name) {
  const std::string extension = Lower(fs::path(name).extension().string());
  return std::any_of(std::begin(kImageExtensions), std::end(kImageExtensions),
                     [&](const char* e) { return extension == e; });
}

// Regular files directly inside `dir` (names only).
std::vector<std::string> FileNames(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code error;
  for (fs::directory_iterator it(dir, error), end; !error && it != end; it.increment(error)) {
    std::error_code type_error;
    if (it->is_regular_file(type_error)) names.push_back(it->path().filename().string());
  }
  return names;
}

std::string Join(const fs::path& dir, const std::string& name) {
  return dir.empty() ? name : (dir / name).string();
}

// A printf pattern with one integer conversion: prefix, "%0Nd" or "%d", suffix.
struct NumberPattern {
  std::string prefix;
  std::string suffix;
  int width = 0;  // zero-padded width; 0 for "%d"

  std::string Format(long long n) const {
    char digits[32];
    std::snprintf(digits, sizeof digits, "%0*lld", width, n);
    return prefix + digits + suffix;
  }
  // The number in `name` when Format(number) == name.
  std::optional<long long> Match(const std::string& name) const {
    if (name.size() <= prefix.size() + suffix.size()) return std::nullopt;
    if (name.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
    if (name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) return std::nullopt;
    const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
    if (digits.size() > 12) return std::nullopt;
    if (!std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      return std::nullopt;
    }
    const long long n = std::stoll(digits);
    if (Format(n) != name) return std::nullopt;
    return n;
  }
};

std::optional<NumberPattern> ParsePattern(const std::string& name) {
  const auto percent = name.find('%');
  if (percent == std::string::npos) return std::nullopt;
  NumberPattern pattern;
  pattern.prefix = name.substr(0, percent);
  size_t i = percent + 1;
  if (i < name.size() && name[i] == '0') {
    ++i;
    size_t start = i;
    while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) ++i;
    if (i == start || i - start > 2) return std::nullopt;
    pattern.width = std::stoi(name.substr(start, i - start));
  }
  if (i >= name.size() || name[i] != 'd') return std::nullopt;
  pattern.suffix = name.substr(i + 1);
  if (pattern.suffix.find('%') != std::string::npos) return std::nullopt;
  return pattern;
}

// Sorts (number, path) and throws at the first gap.
std::vector<std::string> ContiguousOrThrow(std::vector<std::pair<long long, std::string>> frames,
                                           const NumberPattern& pattern, const fs::path& dir,
                                           const std::string& what) {
  std::sort(frames.begin(), frames.end());
  for (size_t i = 1; i < frames.size(); ++i) {
    if (frames[i].first == frames[i - 1].first) {
      throw InputError(what + ": two files have number " + std::to_string(frames[i].first) +
                       " ('" + frames[i - 1].second + "' and '" + frames[i].second + "')");
    }
    if (frames[i].first != frames[i - 1].first + 1) {
      throw InputError(what + ": missing frame '" +
                       Join(dir, pattern.Format(frames[i - 1].first + 1)) +
                       "' (the files run from '" + frames.front().second + "' to '" +
                       frames.back().second + "')");
    }
  }
  std::vector<std::string> paths;
  paths.reserve(frames.size());
  for (auto& frame : frames) paths.push_back(std::move(frame.second));
  return paths;
}

// Reads image files one after another into the caller's buffer.
class ImageSequenceSource final : public VideoSource {
 public:
  ImageSequenceSource(const std::string& spec, std::vector<std::string> files, double fps)
      : VideoSource(spec), files_(std::move(files)) {
    properties_.kind = "image sequence";
    properties_.fps = fps;
    properties_.frame_count = static_cast<int64_t>(files_.size());
    properties_.frame_count_exact = true;
    std::string extension = Lower(fs::path(files_.front()).extension().string());
    if (!extension.empty()) extension.erase(0, 1);
    properties_.codec = extension + " images";
  }

 protected:
  bool ReadImage(cv::Mat* image, std::string* failure) override {
    if (next_ >= files_.size()) return false;
    const std::string& path = files_[next_++];
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (file == nullptr) {
      *failure = "cannot read image '" + path + "'";
      return false;
    }
    std::fseek(file, 0, SEEK_END);
    const long size = std::ftell(file);
    std::fseek(file, 0, SEEK_SET);
    bool ok = size > 0;
    if (ok) {
      bytes_.resize(static_cast<size_t>(size));
      ok = std::fread(bytes_.data(), 1, bytes_.size(), file) == bytes_.size();
    }
    std::fclose(file);
    if (ok) {
      // Decodes into *image, reusing its buffer when the size is unchanged.
      // imdecode(..., dst) cannot tell a failure from a success when dst
      // already holds an image of the same size, so decode into our own Mat
      // (the decoder allocates it) and copy into the caller's reused buffer.
      decoded_ = cv::imdecode(bytes_, cv::IMREAD_COLOR);
      ok = !decoded_.empty();
      if (ok) decoded_.copyTo(*image);
    }
    if (!ok) *failure = "cannot decode image '" + path + "'";
    return ok;
  }

 private:
  std::vector<std::string> files_;
  size_t next_ = 0;
  std::vector<unsigned char> bytes_;
  cv::Mat decoded_;
};

}  // namespace

std::vector<std::string> ListImageSequence(const std::string& spec) {
  const std::string what = "cannot open image sequence '" + spec + "'";
  const fs::path path(spec);
  const fs::path dir = path.parent_path();
  const std::string name = path.filename().string();
  if (dir.string().find('%') != std::string::npos) {
    throw InputError(what + ": the %d must be in the file name, not the folder");
  }
  const std::optional<NumberPattern> pattern = ParsePattern(name);
  if (!pattern) {
    throw InputError(what + ": the pattern needs one %d or %0Nd (as in frames/%04d.png)");
  }
  std::error_code error;
  const fs::path search = dir.empty() ? fs::path(".") : dir;
  if (!fs::is_directory(search, error)) {
    throw InputError(what + ": no such folder '" + search.string() + "'");
  }
  std::vector<std::pair<long long, std::string>> frames;
  for (const std::string& file : FileNames(search)) {
    if (const auto n = pattern->Match(file)) frames.emplace_back(*n, Join(dir, file));
  }
  if (frames.empty()) throw InputError(what + ": no files match");
  return ContiguousOrThrow(std::move(frames), *pattern, dir, what);
}

std::vector<std::string> ListImageFolder(const std::string& folder) {
  const std::string what = "cannot open video '" + folder + "'";
  std::vector<std::string> names = FileNames(folder);
  names.erase(std::remove_if(names.begin(), names.end(),
                             [](const std::string& n) { return !IsImageName(n); }),
              names.end());
  if (names.empty()) throw InputError(what + ": is a directory with no images");
  std::sort(names.begin(), names.end());
  // Numbered shape of the first name: the last run of digits in its stem.
  const std::string& first = names.front();
  const std::string stem = fs::path(first).stem().string();
  const size_t end = stem.find_last_of("0123456789");
  std::optional<NumberPattern> shape;
  if (end != std::string::npos) {
    size_t begin = end;
    while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
    NumberPattern p;
    p.prefix = first.substr(0, begin);
    p.suffix = first.substr(end + 1);
    // Zero-padded when the first number has a leading zero or all have one length.
    p.width = static_cast<int>(end + 1 - begin);
    shape = p;
  }
  std::vector<std::pair<long long, std::string>> frames;
  bool numbered = shape.has_value();
  for (const std::string& name : names) {
    if (!numbered) break;
    std::optional<long long> n = shape->Match(name);
    if (!n) {
      NumberPattern unpadded = *shape;
      unpadded.width = 0;
      n = unpadded.Match(name);
    }
    if (!n) numbered = false;
    else frames.emplace_back(*n, Join(folder, name));
  }
  if (numbered) return ContiguousOrThrow(std::move(frames), *shape, folder, what);
  std::vector<std::string> paths;
  for (const std::string& name : names) paths.push_back(Join(folder, name));
  return paths;
}

std::unique_ptr<VideoSource> OpenImageSequence(const std::string& pattern, double fps) {
  return std::make_unique<ImageSequenceSource>(pattern, ListImageSequence(pattern), fps);
}

std::unique_ptr<VideoSource> OpenImageFolder(const std::string& folder, double fps) {
  return std::make_unique<ImageSequenceSource>(folder, ListImageFolder(folder), fps);
}

}  // namespace takeoff::io::internal
