#include "master/checkpoint_checksum.hpp"

namespace longjump {

CheckpointChecksum::CheckpointChecksum() {
  reset();
}

void CheckpointChecksum::reset() {
  crypto_generichash_init(&state_, nullptr, 0, std::tuple_size_v<Digest>);
}

void CheckpointChecksum::update(std::string_view bytes) {
  crypto_generichash_update(&state_, reinterpret_cast<const unsigned char*>(bytes.data()),
                            bytes.size());
}

CheckpointChecksum::Digest CheckpointChecksum::digest() const {
  crypto_generichash_state finishing = state_;
  Digest out{};
  crypto_generichash_final(&finishing, out.data(), out.size());
  return out;
}

}  // namespace longjump
