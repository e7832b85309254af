// Fast, bounded parsing of whitespace-separated ASCII mesh files (.off,
// TetGen .node/.ele): the file is read in one go, walked line by line and
// split into tokens that are parsed with std::from_chars (locale independent,
// never reads past the end of the buffer).  Internal to TetFlow::Filters.

#ifndef tetflowTextParser_h
#define tetflowTextParser_h

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <system_error>
#include <utility>
#include <vector>

#include <vtksys/SystemTools.hxx>

namespace tetflow
{

class TextFile
{
public:
  /** Tokens kept per line; a longer line reports MaxTokens + 1 tokens. */
  static constexpr size_t MaxTokens = 1024;

  /**
   * Reads the whole file.  On failure returns false and sets `error` to a
   * one-line reason (missing file, not a regular file, read error).
   */
  bool Read(const std::string& fileName, std::string& error)
  {
    this->Buffer.reset();
    this->Begin = this->End = this->Cursor = nullptr;
    this->Line = this->NextLineNumber = 0;
    this->Tokens.clear();

    if (!vtksys::SystemTools::FileExists(fileName))
    {
      error = "no such file";
      return false;
    }
    if (vtksys::SystemTools::FileIsDirectory(fileName))
    {
      error = "is a directory, not a file";
      return false;
    }
    // (A FIFO or a device would block the open or the read: only regular
    // files are read.)
    struct stat status;
    if (::stat(fileName.c_str(), &status) != 0 || !S_ISREG(status.st_mode))
    {
      error = "not a regular file";
      return false;
    }
    std::FILE* fp = vtksys::SystemTools::Fopen(fileName, "rb");
    if (!fp)
    {
      error = std::strerror(errno);
      return false;
    }
    // The size from the open stream (not from the name), so that it matches what is read.
    if (std::fseek(fp, 0, SEEK_END) != 0)
    {
      std::fclose(fp);
      error = "not a seekable file";
      return false;
    }
    const long length = std::ftell(fp);
    std::rewind(fp);
    if (length < 0)
    {
      std::fclose(fp);
      error = "not a seekable file";
      return false;
    }
    const size_t size = static_cast<size_t>(length);
    this->Buffer.reset(new char[size + 1]);
    const size_t got = size ? std::fread(this->Buffer.get(), 1, size, fp) : 0;
    const bool readError = std::ferror(fp) != 0;
    std::fclose(fp);
    if (readError || got != size)
    {
      error = "read error";
      this->Buffer.reset();
      return false;
    }
    this->Buffer[size] = '\0';
    this->Begin = this->Cursor = this->Buffer.get();
    this->End = this->Begin + size;
    // Skip a UTF-8 byte order mark.
    if (size >= 3 && std::memcmp(this->Begin, "\xEF\xBB\xBF", 3) == 0)
    {
      this->Cursor += 3;
    }
    this->NextLineNumber = 1;
    return true;
  }

  size_t Size() const { return static_cast<size_t>(this->End - this->Begin); }

  /** Bytes after the current line. */
  size_t RemainingBytes() const { return static_cast<size_t>(this->End - this->Cursor); }

  /**
   * Advances to the next line with at least one token.  Blank lines are
   * skipped; '#' starts a comment that runs to the end of the line.  Returns
   * false at the end of the file (LineNumber() is then one past the last line).
   */
  bool NextLine()
  {
    this->Tokens.clear();
    while (this->Cursor < this->End)
    {
      const char* start = this->Cursor;
      const char* nl = static_cast<const char*>(
        std::memchr(start, '\n', static_cast<size_t>(this->End - start)));
      const char* stop = nl ? nl : this->End;
      this->Cursor = nl ? nl + 1 : this->End;
      this->Line = this->NextLineNumber++;
      const char* hash =
        static_cast<const char*>(std::memchr(start, '#', static_cast<size_t>(stop - start)));
      if (hash)
      {
        stop = hash;
      }
      const char* p = start;
      while (p < stop)
      {
        while (p < stop && IsSpace(*p))
        {
          ++p;
        }
        if (p == stop)
        {
          break;
        }
        const char* q = p;
        while (q < stop && !IsSpace(*q))
        {
          ++q;
        }
        if (this->Tokens.size() == MaxTokens)
        {
          this->Tokens.emplace_back(p, q); // marks "too many"; the rest is skipped
          break;
        }
        this->Tokens.emplace_back(p, q);
        p = q;
      }
      if (!this->Tokens.empty())
      {
        return true;
      }
    }
    this->Line = this->NextLineNumber;
    return false;
  }

  /** 1-based number of the current line. */
  long long LineNumber() const { return this->Line; }

  size_t NumberOfTokens() const { return this->Tokens.size(); }

  /** Token i as printable text for messages (quoted, shortened, escaped). */
  std::string Quoted(size_t i) const
  {
    std::string s = "'";
    const char* p = this->Tokens[i].first;
    const char* q = this->Tokens[i].second;
    for (int n = 0; p < q; ++p, ++n)
    {
      if (n == 24)
      {
        s += "...";
        break;
      }
      const unsigned char c = static_cast<unsigned char>(*p);
      if (c >= 32 && c < 127)
      {
        s += static_cast<char>(c);
      }
      else
      {
        char hex[8];
        std::snprintf(hex, sizeof(hex), "\\x%02X", c);
        s += hex;
      }
    }
    return s + "'";
  }

  /** Parses token i as a whole integer; false if it is not one or overflows. */
  bool ParseInteger(size_t i, long long& value) const
  {
    const char* p = this->Tokens[i].first;
    const char* q = this->Tokens[i].second;
    if (q - p > 1 && *p == '+' && p[1] != '-')
    {
      ++p;
    }
    const auto r = std::from_chars(p, q, value);
    return r.ec == std::errc() && r.ptr == q;
  }

  /**
   * Parses token i as a whole floating-point number (decimal or scientific,
   * "nan" and "inf" included).  Magnitudes beyond the double range give
   * +-inf, below it +-0.
   */
  bool ParseDouble(size_t i, double& value) const
  {
    const char* p = this->Tokens[i].first;
    const char* q = this->Tokens[i].second;
    if (q - p > 1 && *p == '+' && p[1] != '-')
    {
      ++p;
    }
    const auto r = std::from_chars(p, q, value, std::chars_format::general);
    if (r.ptr != q)
    {
      return false;
    }
    if (r.ec == std::errc())
    {
      return true;
    }
    if (r.ec != std::errc::result_out_of_range)
    {
      return false;
    }
    // Out of range: overflow if the first significant digit is at a
    // positive decimal position (with the exponent), underflow otherwise.
    const bool negative = *p == '-';
    if (negative)
    {
      ++p;
    }
    long long position = 0; // decimal position of the first significant digit, 10^(position-1)
    bool seenPoint = false, seenDigit = false;
    for (; p < q && *p != 'e' && *p != 'E'; ++p)
    {
      if (*p == '.')
      {
        seenPoint = true;
      }
      else if (!seenDigit && *p == '0')
      {
        position -= seenPoint ? 1 : 0;
      }
      else
      {
        seenDigit = true;
        position += seenPoint ? 0 : 1;
      }
    }
    if (p < q)
    {
      ++p;
      long long exponent = 0;
      const bool negativeExponent = *p == '-';
      p += (*p == '-' || *p == '+') ? 1 : 0;
      const auto re = std::from_chars(p, q, exponent);
      if (re.ec == std::errc::result_out_of_range)
      {
        exponent = std::numeric_limits<long long>::max() / 2;
      }
      position = negativeExponent ? position - exponent : position + exponent;
    }
    const double magnitude = position > 0 ? std::numeric_limits<double>::infinity() : 0.0;
    value = negative ? -magnitude : magnitude;
    return true;
  }

private:
  static bool IsSpace(char c)
  {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
  }

  std::unique_ptr<char[]> Buffer;
  const char* Begin = nullptr;
  const char* End = nullptr;
  const char* Cursor = nullptr;
  long long Line = 0;
  long long NextLineNumber = 0;
  std::vector<std::pair<const char*, const char*>> Tokens;
};

/**
 * Whether `count` lines of at least `tokensPerLine` tokens can fit in
 * `bytes` bytes of text: each token takes at least one character and one
 * separator (the last line may lack its newline).
 */
inline bool CountFits(long long count, long long tokensPerLine, size_t bytes)
{
  if (count < 0)
  {
    return false;
  }
  const unsigned long long perLine = 2ULL * static_cast<unsigned long long>(tokensPerLine);
  return static_cast<unsigned long long>(count) <= (static_cast<unsigned long long>(bytes) + 1) / perLine;
}

}

#endif
