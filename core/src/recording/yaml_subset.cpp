// A reader for the YAML metadata.yaml is written in, and yaml-cpp's way of
// quoting scalars (docs/recording.md "The bag and the journal (files)").

#include "recording/yaml_subset.hpp"

#include <cstdio>
#include <optional>
#include <utility>

namespace lapsurgie::recording::detail {

const YamlNode* YamlNode::find(const std::string& key) const {
  for (const auto& [name, value] : map)
    if (name == key) return &value;
  return nullptr;
}

namespace {

struct Line {
  int number = 0;  // 1-based, for messages
  std::size_t indent = 0;
  std::string text;  // without the indentation and a trailing comment
};

// The position of a " #" comment outside quotes, or npos.
std::size_t comment_start(const std::string& text) {
  char quote = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quote == '"' && c == '\\') {
      ++i;
    } else if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '#' && (i == 0 || text[i - 1] == ' ')) {
      return i;
    }
  }
  return std::string::npos;
}

std::string trim_right(std::string text) {
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t' || text.back() == '\r')) text.pop_back();
  return text;
}

class Parser {
 public:
  Parser(std::vector<Line> lines, std::string where) : lines_(std::move(lines)), where_(std::move(where)) {}

  Expected<YamlNode> document() {
    if (lines_.empty()) return YamlNode{};
    auto node = block(lines_[0].indent);
    if (!node) return node;
    if (next_ < lines_.size()) return fail(lines_[next_], "unexpected indentation");
    return node;
  }

 private:
  Error fail(const Line& line, const std::string& what) const {
    return Error{where_ + ": line " + std::to_string(line.number) + ": " + what};
  }

  static bool is_item(const std::string& text) { return text == "-" || text.rfind("- ", 0) == 0; }

  Expected<YamlNode> block(std::size_t indent) {
    if (is_item(lines_[next_].text)) return sequence(indent);
    return mapping(indent);
  }

  // The child of "key:" or "-" with nothing after it: deeper lines, or a
  // sequence at the key's own indentation (yaml-cpp never writes that, others do).
  Expected<YamlNode> child(std::size_t parent_indent, bool parent_is_key) {
    if (next_ >= lines_.size()) return YamlNode{};
    const Line& line = lines_[next_];
    if (line.indent > parent_indent) return block(line.indent);
    if (parent_is_key && line.indent == parent_indent && is_item(line.text)) return sequence(parent_indent);
    return YamlNode{};
  }

  Expected<YamlNode> sequence(std::size_t indent) {
    YamlNode node;
    node.kind = YamlNode::Kind::sequence;
    while (next_ < lines_.size() && lines_[next_].indent == indent && is_item(lines_[next_].text)) {
      Line& line = lines_[next_];
      std::string rest = line.text == "-" ? std::string() : line.text.substr(2);
      std::size_t skip = 0;
      while (skip < rest.size() && rest[skip] == ' ') ++skip;
      rest = rest.substr(skip);
      if (rest.empty()) {
        ++next_;
        auto item = child(indent, false);
        if (!item) return item;
        node.sequence.push_back(std::move(item).value());
      } else if (key_colon(rest) != std::string::npos || is_item(rest)) {
        // "- key: value": a map (or a nested sequence) starting in the item's column.
        line.indent = indent + 2 + skip;
        line.text = rest;
        auto item = block(line.indent);
        if (!item) return item;
        node.sequence.push_back(std::move(item).value());
      } else {
        auto value = scalar(line, rest);
        if (!value) return value;
        node.sequence.push_back(std::move(value).value());
        ++next_;
      }
    }
    return node;
  }

  Expected<YamlNode> mapping(std::size_t indent) {
    YamlNode node;
    node.kind = YamlNode::Kind::map;
    while (next_ < lines_.size() && lines_[next_].indent == indent && !is_item(lines_[next_].text)) {
      const Line& line = lines_[next_];
      const std::size_t colon = key_colon(line.text);
      if (colon == std::string::npos) return fail(line, "expected \"key: value\"");
      auto key = scalar(line, line.text.substr(0, colon));
      if (!key) return key;
      if (node.find(key->scalar) != nullptr) return fail(line, "the key '" + key->scalar + "' appears twice");
      std::string rest = colon + 1 < line.text.size() ? line.text.substr(colon + 1) : std::string();
      while (!rest.empty() && rest.front() == ' ') rest.erase(0, 1);
      if (rest.empty()) {
        ++next_;
        auto value = child(indent, true);
        if (!value) return value;
        node.map.push_back(YamlEntry{key->scalar, std::move(value).value()});
      } else {
        auto value = scalar(line, rest);
        if (!value) return value;
        node.map.push_back(YamlEntry{key->scalar, std::move(value).value()});
        ++next_;
      }
    }
    return node;
  }

  // The ':' that ends a key (followed by a space or the end), outside quotes.
  static std::size_t key_colon(const std::string& text) {
    char quote = 0;
    for (std::size_t i = 0; i < text.size(); ++i) {
      const char c = text[i];
      if (quote == '"' && c == '\\') {
        ++i;
      } else if (quote != 0) {
        if (c == quote) quote = 0;
      } else if ((c == '"' || c == '\'') && i == 0) {
        quote = c;
      } else if (c == ':' && (i + 1 == text.size() || text[i + 1] == ' ')) {
        return i;
      }
    }
    return std::string::npos;
  }

  Expected<YamlNode> scalar(const Line& line, const std::string& raw) const {
    YamlNode node;
    node.kind = YamlNode::Kind::scalar;
    const std::string text = trim_right(raw);
    if (text.empty()) return fail(line, "empty key");
    const char first = text.front();
    if (first == '{' || first == '[' || first == '&' || first == '*' || first == '!' || first == '|' ||
        first == '>')
      return fail(line, "this YAML reader takes block style and plain or quoted scalars only");
    if (first == '\'') {
      if (text.size() < 2 || text.back() != '\'') return fail(line, "unterminated single-quoted scalar");
      for (std::size_t i = 1; i + 1 < text.size(); ++i) {
        node.scalar += text[i];
        if (text[i] == '\'' && text[i + 1] == '\'') ++i;
      }
      return node;
    }
    if (first == '"') return double_quoted(line, text);
    if (text == "~" || text == "null" || text == "Null" || text == "NULL") node.kind = YamlNode::Kind::null;
    node.scalar = text;
    return node;
  }

  Expected<YamlNode> double_quoted(const Line& line, const std::string& text) const {
    YamlNode node;
    node.kind = YamlNode::Kind::scalar;
    std::size_t i = 1;
    for (; i < text.size() && text[i] != '"'; ++i) {
      if (text[i] != '\\') {
        node.scalar += text[i];
        continue;
      }
      if (++i >= text.size()) break;
      switch (text[i]) {
        case 'n': node.scalar += '\n'; break;
        case 't': node.scalar += '\t'; break;
        case 'r': node.scalar += '\r'; break;
        case '0': node.scalar += '\0'; break;
        case '"': node.scalar += '"'; break;
        case '\\': node.scalar += '\\'; break;
        case '/': node.scalar += '/'; break;
        case ' ': node.scalar += ' '; break;
        case 'x':
        case 'u':
        case 'U': {
          const std::size_t digits = text[i] == 'x' ? 2 : text[i] == 'u' ? 4 : 8;
          if (i + digits >= text.size()) return fail(line, "short escape in a double-quoted scalar");
          const unsigned long code = std::stoul(text.substr(i + 1, digits), nullptr, 16);
          append_utf8(node.scalar, code);
          i += digits;
          break;
        }
        default: return fail(line, std::string("unknown escape \\") + text[i]);
      }
    }
    if (i >= text.size()) return fail(line, "unterminated double-quoted scalar");
    if (i + 1 != text.size()) return fail(line, "text after a double-quoted scalar");
    return node;
  }

  static void append_utf8(std::string& out, unsigned long code) {
    if (code < 0x80) {
      out += static_cast<char>(code);
    } else if (code < 0x800) {
      out += static_cast<char>(0xC0 | (code >> 6));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else if (code < 0x10000) {
      out += static_cast<char>(0xE0 | (code >> 12));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (code >> 18));
      out += static_cast<char>(0x80 | ((code >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (code & 0x3F));
    }
  }

  std::vector<Line> lines_;
  std::string where_;
  std::size_t next_ = 0;
};

}  // namespace

Expected<YamlNode> parse_yaml(const std::string& text, const std::string& where) {
  std::vector<Line> lines;
  std::size_t start = 0;
  int number = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string raw = text.substr(start, end - start);
    ++number;
    start = end + 1;
    if (const auto lead = raw.find_first_not_of(" \t");
        lead != std::string::npos && raw.substr(0, lead).find('\t') != std::string::npos)
      return Error{where + ": line " + std::to_string(number) + ": a tab in the indentation"};
    if (const auto comment = comment_start(raw); comment != std::string::npos) raw.erase(comment);
    raw = trim_right(raw);
    const std::size_t indent = raw.find_first_not_of(' ');
    if (indent == std::string::npos) continue;
    std::string content = raw.substr(indent);
    if (content == "---" || content == "...") continue;
    lines.push_back(Line{number, indent, std::move(content)});
    if (end == text.size()) break;
  }
  return Parser(std::move(lines), where).document();
}

std::string yaml_scalar(const std::string& value) {
  // Conservative: plain only for what no YAML reader could take for
  // something else (names, paths, numbers written as text stay strings in
  // rosbag2's reader anyway).
  bool plain = !value.empty();
  for (const char c : value) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '/' || c == '.' || c == '-' || c == '+';
    if (!ok) plain = false;
  }
  if (plain && (value.front() == '-' || value == "true" || value == "false" || value == "null" || value == "~"))
    plain = false;
  if (plain) return value;
  std::string out = "\"";
  for (const char c : value) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escape[8];
          std::snprintf(escape, sizeof escape, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += escape;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace lapsurgie::recording::detail
