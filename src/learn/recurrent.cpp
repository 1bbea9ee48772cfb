#include "learn/recurrent.hpp"

namespace dkf::learn {

namespace {
template <class S>
using CRowMap = Eigen::Map<const RowMat<S>>;
template <class S>
using CVecMap = Eigen::Map<const Vec<S>>;
template <class S>
using ArrMap = Eigen::Map<Eigen::Array<S, Eigen::Dynamic, 1>>;
template <class S>
using CArrMap = Eigen::Map<const Eigen::Array<S, Eigen::Dynamic, 1>>;
}  // namespace

template <class S>
RecurrentLayer<S>::RecurrentLayer(CellType cell, int input_size, int hidden_size,
                                  Eigen::Index offset)
    : cell_(cell), in_(input_size), hid_(hidden_size) {
  const Eigen::Index gh = Eigen::Index(gate_count(cell)) * hid_;
  off_wih_ = offset;
  off_whh_ = off_wih_ + gh * in_;
  off_bih_ = off_whh_ + gh * hid_;
  off_bhh_ = off_bih_ + gh;
}

template <class S>
Eigen::Index RecurrentLayer<S>::parameter_count(CellType cell, int input_size, int hidden_size) {
  const Eigen::Index gh = Eigen::Index(gate_count(cell)) * hidden_size;
  return gh * (input_size + hidden_size + 2);
}

template <class S>
void RecurrentLayer<S>::append_slots(std::vector<ParamSlot>& slots, const std::string& prefix,
                                     int index) const {
  const Eigen::Index gh = Eigen::Index(gate_count(cell_)) * hid_;
  const std::string l = "_l" + std::to_string(index);
  slots.push_back({prefix + "weight_ih" + l, off_wih_, gh, in_});
  slots.push_back({prefix + "weight_hh" + l, off_whh_, gh, hid_});
  slots.push_back({prefix + "bias_ih" + l, off_bih_, gh, 1});
  slots.push_back({prefix + "bias_hh" + l, off_bhh_, gh, 1});
}

template <class S>
void RecurrentLayer<S>::forward(const S* p, const Eigen::Ref<const Mat<S>>& X, int T, int B,
                                const Eigen::Ref<const Mat<S>>& h0,
                                const Eigen::Ref<const Mat<S>>& c0, LayerWork<S>& w) const {
  const Eigen::Index H = hid_, G = Eigen::Index(gate_count(cell_)) * H, TB = Eigen::Index(T) * B;
  const CRowMap<S> Wih(p + off_wih_, G, in_), Whh(p + off_whh_, G, H);
  const CVecMap<S> bih(p + off_bih_, G), bhh(p + off_bhh_, G);
  w.T = T;
  w.B = B;
  w.gates.resize(G, TB);
  w.h.resize(H, TB + B);
  w.h.leftCols(B) = h0;
  // A zero initial state (the default) contributes nothing to the first recurrent product, which is
  // skipped (and, for the GRU, to the recurrent weight gradient of the first step).
  w.zero_h0 = h0.isZero(0);
  // The gates start at their bias plus the input side of every gate at every step, one matrix
  // product outside the time loop (the kernel starts its accumulators at the bias: one pass over
  // the buffer). Both bias vectors for the RNN and the LSTM, as PyTorch keeps them (torch.nn.LSTM
  // docs); the GRU adds b_hn inside the reset gate's product.
  if (cell_ == CellType::Gru)
    w.bias = bih;
  else
    w.bias = bih + bhh;
  set_product_plus_bias<S>(w.gates, Wih, X, w.bias);
  // W_hh multiplies the state at every step: packed once for the sequence, not once per step.
  pack_lhs<S>(w.whh, Whh, B);

  switch (cell_) {
    case CellType::Rnn:
      // The activations are the outputs: stored once, in h (Eq. 20 with sigma = tanh).
      for (int t = 0; t < T; ++t) {
        const Eigen::Index s = Eigen::Index(t) * B;
        auto g = w.gates.middleCols(s, B);
        if (t > 0 || !w.zero_h0) add_product<S>(g, w.whh, Whh, w.h.middleCols(s, B));
        w.h.middleCols(s + B, B) = g.array().tanh();
      }
      break;
    case CellType::Lstm:
      w.c.resize(H, TB + B);
      w.tanh_c.resize(H, TB);
      w.c.leftCols(B) = c0;
      for (int t = 0; t < T; ++t) {
        const Eigen::Index s = Eigen::Index(t) * B;
        auto g = w.gates.middleCols(s, B);
        if (t > 0 || !w.zero_h0) add_product<S>(g, w.whh, Whh, w.h.middleCols(s, B));
        // One pass per sequence over its 4H pre-activations, while they are in cache: the
        // activations replace them (the backward pass needs them), then the cell and the output.
        for (Eigen::Index b = 0; b < B; ++b) {
          S* a = w.gates.col(s + b).data();
          ArrMap<S> i(a, H), f(a + H, H), c(a + 2 * H, H), o(a + 3 * H, H);
          i = i.logistic();  // Eq. 34
          f = f.logistic();  // Eq. 33
          c = c.tanh();      // the candidate, squashed by tanh as in torch.nn.LSTM
          o = o.logistic();  // Eq. 35
          auto cn = w.c.col(s + B + b).array();
          auto tc = w.tanh_c.col(s + b).array();
          cn = f * w.c.col(s + b).array() + i * c;  // Eq. 36
          tc = cn.tanh();
          w.h.col(s + B + b).array() = o * tc;  // Eq. 37
        }
      }
      break;
    case CellType::Gru:
      // torch.nn.GRU docs: n = tanh(W_in x + b_in + r * (W_hn h + b_hn)); h' = (1 - z) n + z h.
      w.ghn.resize(H, TB);
      w.gh.resize(G, B);
      for (int t = 0; t < T; ++t) {
        const Eigen::Index s = Eigen::Index(t) * B;
        auto g = w.gates.middleCols(s, B);
        const auto hp = w.h.middleCols(s, B);
        set_product<S>(w.gh, w.whh, Whh, hp);
        w.gh.colwise() += bhh;
        g.topRows(2 * H) = (g.topRows(2 * H) + w.gh.topRows(2 * H)).array().logistic();
        w.ghn.middleCols(s, B) = w.gh.bottomRows(H);
        g.bottomRows(H) =
            (g.bottomRows(H) + g.topRows(H).cwiseProduct(w.gh.bottomRows(H))).array().tanh();
        w.h.middleCols(s + B, B) =
            g.bottomRows(H) + g.middleRows(H, H).cwiseProduct(hp - g.bottomRows(H));
      }
      break;
  }
}

template <class S>
void RecurrentLayer<S>::backward(const S* p, S* gr, const Eigen::Ref<const Mat<S>>& X, Mat<S>& dH,
                                 Mat<S>* dX, LayerWork<S>& w) const {
  const int T = w.T, B = w.B;
  const Eigen::Index H = hid_, G = Eigen::Index(gate_count(cell_)) * H, TB = Eigen::Index(T) * B;
  const CRowMap<S> Wih(p + off_wih_, G, in_), Whh(p + off_whh_, G, H);
  RowMatMap<S> gWih(gr + off_wih_, G, in_), gWhh(gr + off_whh_, G, H);
  VecMap<S> gbih(gr + off_bih_, G), gbhh(gr + off_bhh_, G);
  w.dgx.resize(G, TB);
  const S one(1);

  pack_lhs<S>(w.whh, Whh.transpose(), B);
  // Bias gradient, summed over the batch and the steps while each column of dgx is in cache.
  w.dbias.setZero(G);
  switch (cell_) {
    case CellType::Rnn:
      for (int t = T - 1; t >= 0; --t) {
        const Eigen::Index s = Eigen::Index(t) * B;
        const auto a = w.h.middleCols(s + B, B).array();
        auto d = w.dgx.middleCols(s, B);
        d = dH.middleCols(s, B).array() * (one - a.square());
        for (Eigen::Index b = 0; b < B; ++b) w.dbias += d.col(b);
        if (t > 0) add_product<S>(dH.middleCols(s - B, B), w.whh, Whh.transpose(), d);
      }
      break;
    case CellType::Lstm:
      w.dc.setZero(H, B);
      for (int t = T - 1; t >= 0; --t) {
        const Eigen::Index s = Eigen::Index(t) * B;
        // Eqs. 33-37 differentiated, one pass per sequence over its gates.
        for (Eigen::Index b = 0; b < B; ++b) {
          const S* a = w.gates.col(s + b).data();
          CArrMap<S> i(a, H), f(a + H, H), c(a + 2 * H, H), o(a + 3 * H, H);
          S* dp = w.dgx.col(s + b).data();
          ArrMap<S> di(dp, H), df(dp + H, H), dg(dp + 2 * H, H), dout(dp + 3 * H, H);
          const auto tc = w.tanh_c.col(s + b).array();
          const auto dh = dH.col(s + b).array();
          auto dc = w.dc.col(b).array();
          dout = dh * tc * o * (one - o);
          dc += dh * o * (one - tc.square());
          di = dc * c * i * (one - i);
          df = dc * w.c.col(s + b).array() * f * (one - f);
          dg = dc * i * (one - c.square());
          dc *= f;
          w.dbias += w.dgx.col(s + b);
        }
        if (t > 0)
          add_product<S>(dH.middleCols(s - B, B), w.whh, Whh.transpose(), w.dgx.middleCols(s, B));
      }
      break;
    case CellType::Gru:
      w.dgh.resize(G, TB);
      for (int t = T - 1; t >= 0; --t) {
        const Eigen::Index s = Eigen::Index(t) * B;
        const auto g = w.gates.middleCols(s, B);
        const auto r = g.topRows(H).array(), z = g.middleRows(H, H).array();
        const auto n = g.bottomRows(H).array();
        const auto hp = w.h.middleCols(s, B).array();
        const auto dh = dH.middleCols(s, B).array();
        auto dx = w.dgx.middleCols(s, B);
        auto dr = w.dgh.middleCols(s, B);
        dx.bottomRows(H) = dh * (one - z) * (one - n.square());
        dr.bottomRows(H) = dx.bottomRows(H).array() * r;
        dx.topRows(H) = dx.bottomRows(H).array() * w.ghn.middleCols(s, B).array() * r * (one - r);
        dx.middleRows(H, H) = dh * (hp - n) * z * (one - z);
        dr.topRows(2 * H) = dx.topRows(2 * H);
        if (t > 0) {
          auto prev = dH.middleCols(s - B, B);
          prev.array() += dh * z;
          add_product<S>(prev, w.whh, Whh.transpose(), dr);
        }
      }
      break;
  }

  // Parameter gradients summed over all steps and the batch: one product each, outside the time
  // loop, with the long dimension T*B as the depth of the product.
  if (cell_ == CellType::Gru) {
    // The first step's recurrent term is left out when the initial state was zero.
    const Eigen::Index skip = w.zero_h0 ? B : 0;
    add_product<S>(gWih, w.dgx, X.transpose());
    gbih += w.dgx.rowwise().sum();
    add_product<S>(gWhh, w.dgh.rightCols(TB - skip), w.h.middleCols(skip, TB - skip).transpose());
    gbhh += w.dgh.rowwise().sum();
  } else {
    // Both weights see the same dgx: d[W_ih W_hh] = dgx [x; h_prev]' is one product, in which dgx
    // is read and packed once, and whose width in + H fills the kernel's tiles better than in
    // alone.
    w.xh.resize(in_ + H, TB);
    w.xh.topRows(in_) = X;
    w.xh.bottomRows(H) = w.h.leftCols(TB);
    w.dw.resize(G, in_ + H);
    set_product<S>(w.dw, w.dgx, w.xh.transpose());
    gWih += w.dw.leftCols(in_);
    gWhh += w.dw.rightCols(H);
    gbih += w.dbias;
    gbhh += w.dbias;
  }
  if (dX) set_product<S>(*dX, Wih.transpose(), w.dgx);
}

template class RecurrentLayer<float>;
template class RecurrentLayer<double>;

}  // namespace dkf::learn
