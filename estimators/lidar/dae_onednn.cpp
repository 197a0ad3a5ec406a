// oneDNN side of the DAE's inference: the folded network's forward pass as a fixed chain of
// primitives over buffers that live as long as the pass.
#include "estimators/lidar/dae_onednn.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <oneapi/dnnl/dnnl.hpp>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace sb::est {

namespace {

using dt = dnnl::memory::data_type;

// float to bfloat16 by round to nearest even, as c10::BFloat16 and oneDNN's reorders do (the
// values here are finite).
std::uint16_t to_bfloat16(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  u += 0x7FFFu + ((u >> 16) & 1u);
  return static_cast<std::uint16_t>(u >> 16);
}

float from_bfloat16(std::uint16_t b) {
  const std::uint32_t u = static_cast<std::uint32_t>(b) << 16;
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

// A dense NHWC image. (oneDNN's fast kernels want dense buffers: a slice of a wider one, as
// for a join without a copy, falls back to its reference convolution.)
dnnl::memory::desc nhwc(int channels, int size, dt type) {
  const dnnl::memory::dim c = channels, s = size;
  return dnnl::memory::desc({1, c, s, s}, type, dnnl::memory::format_tag::nhwc);
}

// LibTorch's nearest source index for upsample_nearest2d from `in` to `out` (ATen UpSample.h):
// exact halving for out = 2 in, else floor(out_index * (float)in / out), clamped.
std::vector<int> nearest_sources(int in, int out) {
  std::vector<int> src(static_cast<std::size_t>(out));
  const float scale = static_cast<float>(in) / static_cast<float>(out);
  for (int o = 0; o < out; ++o) {
    if (out == in) {
      src[o] = o;
    } else if (out == 2 * in) {
      src[o] = o >> 1;
    } else {
      src[o] = std::min(static_cast<int>(std::floor(static_cast<float>(o) * scale)), in - 1);
    }
  }
  return src;
}

}  // namespace

struct DaeOnednnPass::Impl {
  dnnl::engine engine{dnnl::engine::kind::cpu, 0};
  dnnl::stream stream{engine};
  int size = 0;
  bool bf16 = false;
  dt type = dt::f32;
  std::size_t element = 4;  // bytes of one activation
  int input_channels = 0, width = 0, head_channels = 0;
  // The input, and its copy in the head's join (after the decoder's channels), are all zero
  // between passes but for the entries of the pass under way.
  dnnl::memory input, join, head_out;
  struct Step {
    dnnl::primitive primitive;
    std::unordered_map<int, dnnl::memory> args;
    // Or (primitive empty) a copy of `channels` channels a pixel from `from` to `to`: an
    // upsampling with these source rows and columns, or without them a copy into the join.
    dnnl::memory from, to;
    int channels = 0, to_size = 0;
    std::vector<int> rows;
  };
  std::vector<Step> steps;
  std::vector<std::size_t> joined;  // the join offsets of the pass under way's input entries

  dnnl::memory buffer(int channels, int side) {
    return dnnl::memory(nhwc(channels, side, type), engine);
  }

  // A 3x3 convolution from `src` to `dst`, ReLU fused or not. The steps hold the buffers' memory
  // objects themselves, which own them.
  void conv(const DaeConv& c, const dnnl::memory& src, const dnnl::memory& dst, bool relu = true) {
    const dnnl::memory::dim o = c.out, i = c.in;
    if (c.weight.size() != static_cast<std::size_t>(o * i * 9) ||
        c.bias.size() != static_cast<std::size_t>(o)) {
      throw std::invalid_argument("DaeOnednnPass: convolution weights of the wrong size");
    }
    const dnnl::memory::desc w_any({o, i, 3, 3}, type, dnnl::memory::format_tag::any);
    const dnnl::memory::desc b_md({o}, type, dnnl::memory::format_tag::x);
    const dnnl::convolution_forward::desc d(dnnl::prop_kind::forward_inference,
                                            dnnl::algorithm::convolution_direct, src.get_desc(),
                                            w_any, b_md, dst.get_desc(), {1, 1}, {1, 1}, {1, 1});
    dnnl::primitive_attr attr;
    if (relu) {
      dnnl::post_ops ops;
      ops.append_eltwise(1.0f, dnnl::algorithm::eltwise_relu, 0.0f, 0.0f);
      attr.set_post_ops(ops);
    }
    const dnnl::convolution_forward::primitive_desc pd(d, attr, engine);
    // The float32 weights reordered (and in bfloat16 rounded) once, into the kernel's layout.
    dnnl::memory user_w({{o, i, 3, 3}, dt::f32, dnnl::memory::format_tag::oihw}, engine,
                        const_cast<float*>(c.weight.data()));
    dnnl::memory user_b({{o}, dt::f32, dnnl::memory::format_tag::x}, engine,
                        const_cast<float*>(c.bias.data()));
    dnnl::memory w(pd.weights_desc(), engine), b(b_md, engine);
    dnnl::reorder(user_w, w).execute(stream, user_w, w);
    dnnl::reorder(user_b, b).execute(stream, user_b, b);
    stream.wait();
    Step s;
    s.primitive = dnnl::convolution_forward(pd);
    s.args = {{DNNL_ARG_SRC, src}, {DNNL_ARG_WEIGHTS, w}, {DNNL_ARG_BIAS, b}, {DNNL_ARG_DST, dst}};
    steps.push_back(std::move(s));
  }

  void pool(const dnnl::memory& src, const dnnl::memory& dst) {
    const dnnl::pooling_forward::desc d(dnnl::prop_kind::forward_inference,
                                        dnnl::algorithm::pooling_max, src.get_desc(),
                                        dst.get_desc(), {2, 2}, {2, 2}, {0, 0}, {0, 0});
    Step s;
    s.primitive = dnnl::pooling_forward(dnnl::pooling_forward::primitive_desc(d, engine));
    s.args = {{DNNL_ARG_SRC, src}, {DNNL_ARG_DST, dst}};
    steps.push_back(std::move(s));
  }

  void upsample(const dnnl::memory& src, int from_size, const dnnl::memory& dst, int to_size,
                int channels) {
    Step s;
    s.from = src;
    s.to = dst;
    s.channels = channels;
    s.to_size = to_size;
    s.rows = nearest_sources(from_size, to_size);
    steps.push_back(std::move(s));
  }

  // input[offsets[k]] and its place in the join, joined[k], set to value(k).
  template <class T, class Value>
  void place(const std::size_t* offsets, std::size_t n, Value value) {
    T* x = static_cast<T*>(input.get_data_handle());
    T* j = static_cast<T*>(join.get_data_handle());
    for (std::size_t k = 0; k < n; ++k) x[offsets[k]] = j[joined[k]] = value(k);
  }

  void run_copy(const Step& s) const {
    const std::size_t pixel = static_cast<std::size_t>(s.channels) * element;
    const auto* from = static_cast<const std::uint8_t*>(s.from.get_data_handle());
    auto* to = static_cast<std::uint8_t*>(s.to.get_data_handle());
    if (s.rows.empty()) {
      const std::size_t to_pixel = static_cast<std::size_t>(s.to.get_desc().dims()[1]) * element;
      const std::size_t pixels = static_cast<std::size_t>(size) * size;
      for (std::size_t i = 0; i < pixels; ++i)
        copy_pixel(to + i * to_pixel, from + i * pixel, pixel);
      return;
    }
    const std::size_t from_row = static_cast<std::size_t>(s.from.get_desc().dims()[3]) * pixel;
    const std::size_t to_row = static_cast<std::size_t>(s.to_size) * pixel;
    for (int y = 0; y < s.to_size; ++y) {
      std::uint8_t* dst_row = to + static_cast<std::size_t>(y) * to_row;
      if (y > 0 && s.rows[y] == s.rows[y - 1]) {  // the row above again
        std::memcpy(dst_row, dst_row - to_row, to_row);
        continue;
      }
      const std::uint8_t* src_row = from + static_cast<std::size_t>(s.rows[y]) * from_row;
      for (int x = 0; x < s.to_size; ++x) {
        copy_pixel(dst_row + static_cast<std::size_t>(x) * pixel,
                   src_row + static_cast<std::size_t>(s.rows[x]) * pixel, pixel);
      }
    }
  }

  // One pixel's channels: whole 8-byte words (16 or 32 channels here), else memcpy.
  static void copy_pixel(std::uint8_t* to, const std::uint8_t* from, std::size_t bytes) {
    if (bytes % 8 != 0) {
      std::memcpy(to, from, bytes);
      return;
    }
    for (std::size_t w = 0; w < bytes; w += 8) {
      std::uint64_t v;
      std::memcpy(&v, from + w, 8);
      std::memcpy(to + w, &v, 8);
    }
  }
};

DaeOnednnPass::DaeOnednnPass(const std::vector<DaeConv>& convs, const DaeConv& head, int size,
                             bool bfloat16)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (convs.size() != 12) throw std::invalid_argument("DaeOnednnPass: 12 convolutions expected");
  const int w = convs[0].out, w2 = convs[2].out, c0 = convs[0].in;
  const int chain[12][2] = {{c0, w},  {w, w},   {w, w2},  {w2, w2}, {w2, w2}, {w2, w2},
                            {w2, w2}, {w2, w2}, {w2, w2}, {w2, w2}, {w2, w},  {w, w}};
  for (int k = 0; k < 12; ++k) {
    if (convs[k].in != chain[k][0] || convs[k].out != chain[k][1]) {
      throw std::invalid_argument("DaeOnednnPass: convolution " + std::to_string(k) +
                                  " does not chain");
    }
  }
  if (head.in != w + c0 || size < 4) {
    throw std::invalid_argument("DaeOnednnPass: the head does not take decoder and input");
  }
  // oneDNN's own errors (no kernel for this precision on this CPU, say) as runtime errors.
  try {
    m.size = size;
    m.bf16 = bfloat16;
    m.type = bfloat16 ? dt::bf16 : dt::f32;
    m.element = bfloat16 ? 2 : 4;
    m.input_channels = c0;
    m.width = w;
    m.head_channels = head.out;
    const int s1 = size, s2 = s1 / 2, s3 = s2 / 2;
    m.input = m.buffer(c0, s1);
    std::memset(m.input.get_data_handle(), 0, m.input.get_desc().get_size());
    // Encoder.
    dnnl::memory a = m.buffer(w, s1), b = m.buffer(w, s1);
    m.conv(convs[0], m.input, a);
    m.conv(convs[1], a, b);
    dnnl::memory p = m.buffer(w, s2), q = m.buffer(w2, s2), r = m.buffer(w2, s2);
    m.pool(b, p);
    m.conv(convs[2], p, q);
    m.conv(convs[3], q, r);
    dnnl::memory t = m.buffer(w2, s3), u = m.buffer(w2, s3);
    m.pool(r, t);
    m.conv(convs[4], t, u);
    m.conv(convs[5], u, t);
    // Decoder.
    m.conv(convs[6], t, u);
    m.conv(convs[7], u, t);
    m.upsample(t, s3, q, s2, w2);
    m.conv(convs[8], q, r);
    m.conv(convs[9], r, q);
    dnnl::memory e = m.buffer(w2, s1);
    m.upsample(q, s2, e, s1, w2);
    m.conv(convs[10], e, a);
    m.conv(convs[11], a, b);
    // The head sees the decoder's output beside the input (LibTorch's cat, in that order): the
    // input's entries are written into the join as into the input, the decoder's copied in.
    m.join = m.buffer(w + c0, s1);
    std::memset(m.join.get_data_handle(), 0, m.join.get_desc().get_size());
    Impl::Step copy;
    copy.from = b;
    copy.to = m.join;
    copy.channels = w;
    m.steps.push_back(std::move(copy));
    m.head_out = m.buffer(head.out, s1);
    m.conv(head, m.join, m.head_out, false);
  } catch (const dnnl::error& e) {
    throw std::runtime_error(std::string("oneDNN cannot run the DAE pass: ") + e.what());
  }
}

DaeOnednnPass::~DaeOnednnPass() = default;

int DaeOnednnPass::size() const { return impl_->size; }
bool DaeOnednnPass::bfloat16() const { return impl_->bf16; }

void DaeOnednnPass::run(const std::size_t* offsets, const float* values, std::size_t n,
                        const std::size_t* out_offsets, std::size_t m, float* out) {
  Impl& p = *impl_;
  const std::size_t c0 = static_cast<std::size_t>(p.input_channels);
  const std::size_t limit = static_cast<std::size_t>(p.size) * p.size * c0;
  const std::size_t head_limit = static_cast<std::size_t>(p.size) * p.size * p.head_channels;
  for (std::size_t k = 0; k < n; ++k) {
    if (offsets[k] >= limit) throw std::out_of_range("DaeOnednnPass: input offset outside");
  }
  for (std::size_t k = 0; k < m; ++k) {
    if (out_offsets[k] >= head_limit) throw std::out_of_range("DaeOnednnPass: output outside");
  }
  // An input offset's place in the join: after the decoder's channels of its pixel.
  const std::size_t w = static_cast<std::size_t>(p.width);
  p.joined.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    p.joined[k] = offsets[k] / c0 * (c0 + w) + w + offsets[k] % c0;
  }
  if (p.bf16) {
    p.place<std::uint16_t>(offsets, n, [&](std::size_t k) { return to_bfloat16(values[k]); });
  } else {
    p.place<float>(offsets, n, [&](std::size_t k) { return values[k]; });
  }
  const auto clear = [&] {  // the input back to zero, entry by entry (no primitive writes it)
    if (p.bf16) {
      p.place<std::uint16_t>(offsets, n, [](std::size_t) { return std::uint16_t{0}; });
    } else {
      p.place<float>(offsets, n, [](std::size_t) { return 0.0f; });
    }
  };
  try {
    for (const Impl::Step& s : p.steps) {
      if (s.primitive) {
        s.primitive.execute(p.stream, s.args);
      } else {
        p.stream.wait();  // the copies read what the primitives wrote
        p.run_copy(s);
      }
    }
    p.stream.wait();
  } catch (const dnnl::error& e) {
    clear();
    throw std::runtime_error(std::string("oneDNN failed in the DAE pass: ") + e.what());
  }
  if (p.bf16) {
    const auto* h = static_cast<const std::uint16_t*>(p.head_out.get_data_handle());
    for (std::size_t k = 0; k < m; ++k) out[k] = from_bfloat16(h[out_offsets[k]]);
  } else {
    const auto* h = static_cast<const float*>(p.head_out.get_data_handle());
    for (std::size_t k = 0; k < m; ++k) out[k] = h[out_offsets[k]];
  }
  clear();
}

}  // namespace sb::est
