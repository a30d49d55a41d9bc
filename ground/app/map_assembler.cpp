#include "app/map_assembler.hpp"

#include <cmath>

namespace mcq::ground::app {

MapAssembler::MapAssembler(std::uint32_t request_id, std::string issuer, const Config& config)
    : request_id_(request_id), issuer_(std::move(issuer)), config_(config) {}

MapAssembler::Status MapAssembler::add(const MapChunkView& c) {
  if (c.request_id != request_id_ || c.issuer != issuer_) return Status::Ignored;
  if (!error_.empty()) return Status::Error;
  auto fail = [&](const std::string& why) {
    error_ = why;
    return Status::Error;
  };
  if (c.count == 0) return fail("the flight stack has no map to send (chunk count 0)");
  if (c.count > config_.max_chunks)
    return fail("chunk count " + std::to_string(c.count) + " exceeds the limit of " +
                std::to_string(config_.max_chunks));
  if (count_ == 0) {
    count_ = c.count;
    chunks_.resize(count_);
    have_.assign(count_, false);
    resolution_m_ = c.resolution_m;
  } else if (c.count != count_) {
    return fail("chunk " + std::to_string(c.index) + " says count " + std::to_string(c.count) +
                ", earlier chunks said " + std::to_string(count_));
  }
  if (c.index >= count_)
    return fail("chunk index " + std::to_string(c.index) + " is not below count " +
                std::to_string(count_));
  if (!std::isfinite(c.resolution_m) || c.resolution_m <= 0.0)
    return fail("chunk " + std::to_string(c.index) + " has an invalid resolution_m");
  const std::size_t n = c.data ? c.data->size() : 0;
  if (n > config_.max_chunk_bytes)
    return fail("chunk " + std::to_string(c.index) + " has " + std::to_string(n) +
                " bytes, above the limit of " + std::to_string(config_.max_chunk_bytes));
  if (have_[c.index]) return Status::Ignored;  // a resend
  if (c.data) chunks_[c.index] = *c.data;
  have_[c.index] = true;
  ++received_;
  return complete() ? Status::Complete : Status::Accepted;
}

std::vector<std::uint8_t> MapAssembler::bytes() const {
  std::size_t total = 0;
  for (const auto& c : chunks_) total += c.size();
  std::vector<std::uint8_t> out;
  out.reserve(total);
  for (const auto& c : chunks_) out.insert(out.end(), c.begin(), c.end());
  return out;
}

}  // namespace mcq::ground::app
