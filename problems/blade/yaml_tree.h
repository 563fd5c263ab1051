#pragma once

// A small read-only YAML document tree built from libyaml's event parser,
// for the windIO reader (windio.cc). Nodes are 16-byte records in one
// vector, scalars views into one arena, so memory stays a small multiple of
// the text (docs/blades.md, "Checks"). Anchors and aliases are supported
// (an alias is the anchored node itself); merge keys (`<<`) are refused.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace bladepath::yaml {

enum class Kind : std::uint8_t { kUndefined, kNull, kScalar, kSequence, kMap };

// A document Parse refuses: the message and the 1-based line (0: unknown).
class ParseError : public std::runtime_error {
 public:
  ParseError(const std::string& message, std::size_t line)
      : std::runtime_error(message), line_(line) {}
  std::size_t line() const { return line_; }

 private:
  std::size_t line_;
};

// Malformed YAML, in the parser's words.
class SyntaxError : public ParseError {
  using ParseError::ParseError;
};

// More nodes than the caller allows.
class NodeLimitError : public ParseError {
  using ParseError::ParseError;
};

class Tree;

// A view of one node of a Tree (which must outlive it). A missing map key
// or sequence index gives an undefined node, as yaml-cpp's lookups do.
class Node {
 public:
  Kind kind() const;
  bool IsDefined() const { return kind() != Kind::kUndefined; }
  bool IsScalar() const { return kind() == Kind::kScalar; }
  bool IsSequence() const { return kind() == Kind::kSequence; }
  bool IsMap() const { return kind() == Kind::kMap; }
  // The scalar's text (empty for other kinds); c_str() is NUL-terminated.
  std::string_view Scalar() const;
  const char* c_str() const;
  // Items of a sequence, pairs of a map, 0 otherwise.
  std::size_t size() const;
  // The i-th item of a sequence.
  Node operator[](std::size_t i) const;
  // The value of the first pair whose key is the scalar `key`.
  Node operator[](std::string_view key) const;

 private:
  friend class Tree;
  friend class Builder;
  static constexpr std::uint32_t kNone = 0xffffffffu;
  Node(const Tree* tree, std::uint32_t index) : tree_(tree), index_(index) {}
  const Tree* tree_;
  std::uint32_t index_;
};

class Tree {
 public:
  // The first document of `text` (none: a null root). Throws SyntaxError,
  // or NodeLimitError past `max_nodes` nodes and aliases, which bounds the
  // tree's memory and the parse's time whatever the text's density.
  // `on_root` sees the root as soon as it starts (a container still
  // empty), so a check of its kind comes before any later error.
  static Tree Parse(std::string_view text, std::size_t max_nodes = SIZE_MAX,
                    const std::function<void(Node)>& on_root = nullptr);
  Node Root() const { return Node(this, root_); }

 private:
  friend class Node;
  friend class Builder;
  struct Item {
    Kind kind;
    // Scalar: offset and length in arena_; sequence or map: first entry in
    // children_ and the entry count (a map's keys and values alternate).
    std::uint32_t first, count;
  };
  std::vector<Item> items_;
  std::vector<std::uint32_t> children_;
  std::string arena_;
  std::uint32_t root_ = Node::kNone;
};

}  // namespace bladepath::yaml
