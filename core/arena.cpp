#include "core/arena.h"

#include <new>

namespace cvrsplat::core {

// The slow path of allocate: the request does not fit the last block. The
// new block holds at least the request; the size the owner announced (a
// bound of what is still to come) if any, else twice the last block, so the
// number of blocks stays logarithmic in the total.
void* Arena::allocate_block(size_t bytes) {
  const size_t size = std::max(bytes, next_block_ ? next_block_ : 2 * (top_ ? top_->size : 0));
  void* raw = ::operator new(sizeof(Block) + size);
  top_ = ::new (raw) Block{top_, size};
  next_block_ = 0;
  spent_ += used_;
  used_ = bytes;
  return top_->bytes();
}

void Arena::release() {
  while (top_) {
    Block* prev = top_->prev;
    ::operator delete(top_);
    top_ = prev;
  }
  used_ = spent_ = 0;
}

size_t Arena::blocks() const {
  size_t n = 0;
  for (const Block* b = top_; b; b = b->prev) ++n;
  return n;
}

size_t Arena::capacity() const {
  size_t n = 0;
  for (const Block* b = top_; b; b = b->prev) n += b->size;
  return n;
}

}  // namespace cvrsplat::core
