#pragma once
/// The tokens of a `.mln` or `.db` file as the formatter sees them: every byte that is not white
/// space belongs to exactly one token, comments included. Identifiers follow the grammar's rules
/// (grammar/x3/grammar_def.hpp: `id_tail`), so a token is never split where the grammar reads
/// one name, and numbers (`1.5e-3`) come out as one word.

#include <cstddef>
#include <string_view>
#include <vector>

namespace ksmc::format {

struct Token {
  enum class Kind {
    Word,          ///< identifier, number or keyword (`v`, `EXIST`, `include`)
    String,        ///< "quoted" (an unterminated one runs to the end of the line)
    Operator,      ///< `<=>`, `=>`, `!=`, `=/=`, `...`, `---`, or one punctuation character
    LineComment,   ///< `// ...` up to the end of the line (newline excluded)
    BlockComment,  ///< `/* ... */`, possibly over several lines
  };
  Kind kind = Kind::Word;
  std::size_t begin = 0;  ///< byte offset into the text
  std::size_t end = 0;    ///< one past the last byte

  [[nodiscard]] std::string_view text(std::string_view source) const {
    return source.substr(begin, end - begin);
  }
  [[nodiscard]] bool is_comment() const {
    return kind == Kind::LineComment || kind == Kind::BlockComment;
  }
};

/// Splits `text` into tokens (in order). Never fails: a stray byte is a one-byte Operator.
std::vector<Token> tokenize(std::string_view text);

}  // namespace ksmc::format
