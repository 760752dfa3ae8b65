#include "identification/reader_common.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

namespace nanoteleop::identification::reader_detail {

FileBytes ReadFileBytes(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    ThrowAfmDataError(FileNameOf(path), std::string("cannot open the file (") + std::strerror(errno) +
                                            "); check the path '" + path + "'");
  }
  struct stat info {};
  if (::fstat(fd, &info) != 0 || !S_ISREG(info.st_mode)) {
    ::close(fd);
    ThrowAfmDataError(FileNameOf(path), "not a regular file; check the path '" + path + "'");
  }
  // One read() into a heap buffer: mapping the file instead costs page faults and, at unmap, a TLB shootdown
  // on every core — more than copying a force curve's few hundred kB (docs/performance.md).
  FileBytes bytes(static_cast<std::size_t>(info.st_size));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t got = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) break;
    done += static_cast<std::size_t>(got);
  }
  const int read_errno = errno;
  ::close(fd);
  if (done != bytes.size()) {
    ThrowAfmDataError(FileNameOf(path), std::string("read error (") + std::strerror(read_errno) +
                                            "); check the file '" + path + "'");
  }
  return bytes;
}

std::string ToLower(std::string_view text) {
  std::string result(text);
  for (char& c : result) {
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  }
  return result;
}

bool StartsWith(std::string_view text, std::string_view prefix) { return text.substr(0, prefix.size()) == prefix; }
bool EndsWith(std::string_view text, std::string_view suffix) {
  return text.size() >= suffix.size() && text.substr(text.size() - suffix.size()) == suffix;
}

std::vector<std::string_view> SplitLines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (end == text.size() && line.empty()) break;
    lines.push_back(line);
    start = end + 1;
  }
  return lines;
}

namespace {

void AppendUtf8(std::string& out, unsigned code) {
  if (code < 0x80) {
    out.push_back(static_cast<char>(code));
  } else if (code < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (code >> 6)));
    out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xE0 | (code >> 12)));
    out.push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
  }
}

// Resolves .properties escapes in `text`.
std::string Unescape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c != '\\' || i + 1 == text.size()) {
      out.push_back(c);
      continue;
    }
    const char e = text[++i];
    switch (e) {
      case 't': out.push_back('\t'); break;
      case 'n': out.push_back('\n'); break;
      case 'r': out.push_back('\r'); break;
      case 'f': out.push_back('\f'); break;
      case 'u': {
        unsigned code = 0;
        if (i + 4 < text.size()) {
          const auto [ptr, error] = std::from_chars(text.data() + i + 1, text.data() + i + 5, code, 16);
          if (error == std::errc() && ptr == text.data() + i + 5) {
            AppendUtf8(out, code);
            i += 4;
            break;
          }
        }
        out.push_back('u');
        break;
      }
      default: out.push_back(e); break;
    }
  }
  return out;
}

}  // namespace

Properties ParseProperties(std::string_view text) {
  Properties properties;
  const std::vector<std::string_view> lines = SplitLines(text);
  std::string logical;
  for (std::size_t l = 0; l < lines.size(); ++l) {
    std::string_view line = lines[l];
    // Leading whitespace is not part of a key (nor of a continuation).
    while (!line.empty() && (line.front() == ' ' || line.front() == '\t' || line.front() == '\f')) {
      line.remove_prefix(1);
    }
    if (logical.empty() && (line.empty() || line.front() == '#' || line.front() == '!')) continue;
    // A line ending in an odd number of backslashes continues on the next line.
    std::size_t backslashes = 0;
    while (backslashes < line.size() && line[line.size() - 1 - backslashes] == '\\') ++backslashes;
    if (backslashes % 2 == 1) {
      logical.append(line.substr(0, line.size() - 1));
      continue;
    }
    logical.append(line);
    // Split key and value at the first unescaped '=', ':' or whitespace.
    std::size_t split = 0;
    while (split < logical.size()) {
      const char c = logical[split];
      if (c == '\\') {
        split += 2;
        continue;
      }
      if (c == '=' || c == ':' || c == ' ' || c == '\t') break;
      ++split;
    }
    split = std::min(split, logical.size());
    std::string key = Unescape(std::string_view(logical).substr(0, split));
    std::size_t value_start = split;
    while (value_start < logical.size() && (logical[value_start] == ' ' || logical[value_start] == '\t')) {
      ++value_start;
    }
    if (value_start < logical.size() && (logical[value_start] == '=' || logical[value_start] == ':')) {
      ++value_start;
    }
    while (value_start < logical.size() && (logical[value_start] == ' ' || logical[value_start] == '\t')) {
      ++value_start;
    }
    properties.insert_or_assign(std::move(key), Unescape(std::string_view(logical).substr(value_start)));
    logical.clear();
  }
  return properties;
}

const std::string* FindProperty(const Properties& properties, std::string_view key) {
  const auto it = properties.find(key);
  return it == properties.end() ? nullptr : &it->second;
}

std::map<std::string, std::string, std::less<>> ParseFlatJsonObject(std::string_view json) {
  nlohmann::json object;
  try {
    object = nlohmann::json::parse(json);
  } catch (const nlohmann::json::parse_error& error) {
    // what() is "[json.exception.parse_error.101] parse error at line 2, column 5: syntax error ..."; the tag is
    // the library's, not the user's.
    const std::string_view what = error.what();
    const std::size_t tag_end = what.find("] ");
    throw common::ValidationError(std::string(tag_end == std::string_view::npos ? what : what.substr(tag_end + 2)));
  }
  if (!object.is_object()) {
    throw common::ValidationError(std::string("expected a JSON object, not ") + object.type_name());
  }
  std::map<std::string, std::string, std::less<>> result;
  for (const auto& [key, value] : object.items()) {
    result.emplace(key, value.is_string() ? value.get<std::string>() : value.dump());
  }
  return result;
}

void ThrowGiveOption(std::string_view source, std::string_view what, std::string_view option) {
  ThrowAfmDataError(source, OptionMessage().Text(what).Text("; give ").Field(option));
}

AfmCurve FinishCurve(AfmCurve curve) {
  AfmMetadata& meta = curve.metadata;
  if (meta.session_id.empty()) {
    meta.session_id = FileNameOf(meta.source_file);
    meta.curve_id = meta.session_id + ":" + std::to_string(meta.index);
  }
  curve.ValidateOrThrow(2);
  return curve;
}

std::string FormatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

}  // namespace nanoteleop::identification::reader_detail
