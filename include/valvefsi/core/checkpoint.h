// Binary checkpoint streams: plain numbers, vectors and maps written in the machine's byte order
// (a checkpoint is read back by the same build on the same machine; it is not an archive format).
#ifndef valvefsi_core_checkpoint_h
#define valvefsi_core_checkpoint_h

#include <valvefsi/core/exceptions.h>

#include <Eigen/Dense>

#include <cstdint>
#include <istream>
#include <map>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

namespace valvefsi
{
  /// Writes a checkpoint; every item is preceded by nothing but its size where it has one.
  class CheckpointWriter
  {
  public:
    explicit CheckpointWriter(std::ostream &out)
      : out(out)
    {}

    template <typename T>
    CheckpointWriter &
    operator<<(const T &x)
    {
      static_assert(std::is_arithmetic_v<T>, "plain numbers only");
      out.write(reinterpret_cast<const char *>(&x), sizeof(T));
      return *this;
    }
    CheckpointWriter &
    operator<<(const std::string &x)
    {
      *this << std::uint64_t(x.size());
      out.write(x.data(), x.size());
      return *this;
    }
    CheckpointWriter &
    operator<<(const Eigen::VectorXd &x)
    {
      *this << std::uint64_t(x.size());
      out.write(reinterpret_cast<const char *>(x.data()), sizeof(double) * x.size());
      return *this;
    }
    template <typename T>
    CheckpointWriter &
    operator<<(const std::vector<T> &x)
    {
      *this << std::uint64_t(x.size());
      for (const auto &y : x)
        *this << y;
      return *this;
    }
    template <typename A, typename B>
    CheckpointWriter &
    operator<<(const std::pair<A, B> &x)
    {
      return *this << x.first << x.second;
    }
    template <typename K, typename V>
    CheckpointWriter &
    operator<<(const std::map<K, V> &x)
    {
      *this << std::uint64_t(x.size());
      for (const auto &y : x)
        *this << y.first << y.second;
      return *this;
    }

  private:
    std::ostream &out;
  };

  /// Reads what CheckpointWriter wrote; a short or corrupt file throws InputError naming it.
  class CheckpointReader
  {
  public:
    CheckpointReader(std::istream &in, std::string file)
      : in(in)
      , file(std::move(file))
    {}

    template <typename T>
    CheckpointReader &
    operator>>(T &x)
    {
      static_assert(std::is_arithmetic_v<T>, "plain numbers only");
      in.read(reinterpret_cast<char *>(&x), sizeof(T));
      check();
      return *this;
    }
    CheckpointReader &
    operator>>(std::string &x)
    {
      x.resize(size(1));
      in.read(x.data(), x.size());
      check();
      return *this;
    }
    CheckpointReader &
    operator>>(Eigen::VectorXd &x)
    {
      x.resize(size(sizeof(double)));
      in.read(reinterpret_cast<char *>(x.data()), sizeof(double) * x.size());
      check();
      return *this;
    }
    template <typename T>
    CheckpointReader &
    operator>>(std::vector<T> &x)
    {
      x.resize(size(1));
      for (auto &y : x)
        *this >> y;
      return *this;
    }
    template <typename A, typename B>
    CheckpointReader &
    operator>>(std::pair<A, B> &x)
    {
      return *this >> x.first >> x.second;
    }
    template <typename K, typename V>
    CheckpointReader &
    operator>>(std::map<K, V> &x)
    {
      x.clear();
      const std::uint64_t n = size(1);
      for (std::uint64_t i = 0; i < n; ++i)
        {
          K k;
          V v;
          *this >> k >> v;
          x.emplace(k, v);
        }
      return *this;
    }

  private:
    void
    check() const
    {
      if (!in)
        throw InputError("checkpoint '" + file + "': file ends early or cannot be read");
    }
    /// A length that fits in what is left of the file (guards against corrupt sizes).
    std::uint64_t
    size(const std::size_t bytes_per_item)
    {
      std::uint64_t n = 0;
      *this >> n;
      if (n > (std::uint64_t(1) << 40) / bytes_per_item)
        throw InputError("checkpoint '" + file + "': corrupt length " + std::to_string(n));
      return n;
    }

    std::istream &in;
    std::string   file;
  };
} // namespace valvefsi

#endif
