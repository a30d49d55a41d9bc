#pragma once
// Reassembles the OctoMap binary that the flight sends as MapChunk messages
// (idl/mcq_mission.idl) for one map request. Pure: no DDS; chunks may come in
// any order, duplicates are ignored, inconsistent ones are reported.
#include <cstdint>
#include <string>
#include <vector>

namespace mcq::ground::app {

struct MapChunkView {
  std::uint32_t request_id = 0;
  std::string issuer;
  std::uint32_t index = 0;
  std::uint32_t count = 0;
  double resolution_m = 0.0;
  const std::vector<std::uint8_t>* data = nullptr;  // not owned
};

class MapAssembler {
 public:
  struct Config {
    std::uint32_t max_chunks = 4096;             // 4096 x 256 KiB = 1 GiB
    std::size_t max_chunk_bytes = 256u * 1024u;  // idl: at most 256 KiB each
  };
  enum class Status { Ignored, Accepted, Complete, Error };

  MapAssembler(std::uint32_t request_id, std::string issuer, const Config& config);
  MapAssembler(std::uint32_t request_id, std::string issuer)
      : MapAssembler(request_id, std::move(issuer), Config{}) {}

  // Ignored: another request's chunk or a duplicate. Error: see error().
  Status add(const MapChunkView& chunk);

  bool complete() const { return count_ > 0 && received_ == count_; }
  std::uint32_t received() const { return received_; }
  std::uint32_t count() const { return count_; }
  double resolution_m() const { return resolution_m_; }
  const std::string& error() const { return error_; }
  // The chunks in index order; only meaningful when complete().
  std::vector<std::uint8_t> bytes() const;

 private:
  std::uint32_t request_id_;
  std::string issuer_;
  Config config_;
  std::uint32_t count_ = 0;
  std::uint32_t received_ = 0;
  double resolution_m_ = 0.0;
  std::vector<std::vector<std::uint8_t>> chunks_;
  std::vector<bool> have_;
  std::string error_;
};

}  // namespace mcq::ground::app
