#include "learn/recurrent.hpp"

namespace dkf::learn {

namespace {
template <class S>
using CRowMap = Eigen::Map<const RowMat<S>>;
template <class S>
using CVecMap = Eigen::Map<const Vec<S>>;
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
  // The input side of every gate at every step is one matrix product, outside the time loop.
  w.gates.noalias() = Wih * X;
  if (cell_ == CellType::Gru) {
    w.gates.colwise() += bih;
  } else {
    // Both bias vectors, as PyTorch keeps them (torch.nn.LSTM docs); summed into a buffer because
    // Eigen would evaluate the sum into a fresh temporary for a column-wise update.
    w.bias = bih + bhh;
    w.gates.colwise() += w.bias;
  }

  switch (cell_) {
    case CellType::Rnn:
      for (int t = 0; t < T; ++t) {
        auto g = w.gates.middleCols(Eigen::Index(t) * B, B);
        g.noalias() += Whh * w.h.middleCols(Eigen::Index(t) * B, B);
        g = g.array().tanh();  // Eq. 20 with sigma = tanh
        w.h.middleCols(Eigen::Index(t + 1) * B, B) = g;
      }
      break;
    case CellType::Lstm:
      w.c.resize(H, TB + B);
      w.tanh_c.resize(H, TB);
      w.c.leftCols(B) = c0;
      for (int t = 0; t < T; ++t) {
        const Eigen::Index s = Eigen::Index(t) * B;
        auto g = w.gates.middleCols(s, B);
        g.noalias() += Whh * w.h.middleCols(s, B);
        g.topRows(2 * H) = g.topRows(2 * H).array().logistic();  // i (Eq. 34), f (Eq. 33)
        g.middleRows(2 * H, H) = g.middleRows(2 * H, H).array().tanh();
        g.bottomRows(H) = g.bottomRows(H).array().logistic();  // o (Eq. 35)
        // Eq. 36, with the candidate g squashed by tanh as in torch.nn.LSTM
        w.c.middleCols(s + B, B) = g.middleRows(H, H).cwiseProduct(w.c.middleCols(s, B)) +
                                   g.topRows(H).cwiseProduct(g.middleRows(2 * H, H));
        w.tanh_c.middleCols(s, B) = w.c.middleCols(s + B, B).array().tanh();
        w.h.middleCols(s + B, B) =
            g.bottomRows(H).cwiseProduct(w.tanh_c.middleCols(s, B));  // Eq. 37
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
        w.gh.noalias() = Whh * hp;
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

  switch (cell_) {
    case CellType::Rnn:
      for (int t = T - 1; t >= 0; --t) {
        const Eigen::Index s = Eigen::Index(t) * B;
        const auto a = w.gates.middleCols(s, B).array();
        auto d = w.dgx.middleCols(s, B);
        d = dH.middleCols(s, B).array() * (one - a.square());
        if (t > 0) dH.middleCols(s - B, B).noalias() += Whh.transpose() * d;
      }
      break;
    case CellType::Lstm:
      w.dc.setZero(H, B);
      for (int t = T - 1; t >= 0; --t) {
        const Eigen::Index s = Eigen::Index(t) * B;
        const auto g = w.gates.middleCols(s, B);
        const auto i = g.topRows(H).array(), f = g.middleRows(H, H).array();
        const auto c = g.middleRows(2 * H, H).array(), o = g.bottomRows(H).array();
        const auto tc = w.tanh_c.middleCols(s, B).array();
        const auto dh = dH.middleCols(s, B).array();
        auto d = w.dgx.middleCols(s, B);
        d.bottomRows(H) = dh * tc * o * (one - o);
        w.dc.array() += dh * o * (one - tc.square());
        d.topRows(H) = w.dc.array() * c * i * (one - i);
        d.middleRows(H, H) = w.dc.array() * w.c.middleCols(s, B).array() * f * (one - f);
        d.middleRows(2 * H, H) = w.dc.array() * i * (one - c.square());
        w.dc.array() *= f;
        if (t > 0) dH.middleCols(s - B, B).noalias() += Whh.transpose() * d;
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
          prev.noalias() += Whh.transpose() * dr;
        }
      }
      break;
  }

  // Parameter gradients summed over all steps: one product each, outside the time loop.
  const auto hprev = w.h.leftCols(TB);
  gWih.noalias() += w.dgx * X.transpose();
  gbih += w.dgx.rowwise().sum();
  if (cell_ == CellType::Gru) {
    gWhh.noalias() += w.dgh * hprev.transpose();
    gbhh += w.dgh.rowwise().sum();
  } else {
    gWhh.noalias() += w.dgx * hprev.transpose();
    gbhh += w.dgx.rowwise().sum();
  }
  if (dX) dX->noalias() = Wih.transpose() * w.dgx;
}

template class RecurrentLayer<float>;
template class RecurrentLayer<double>;

}  // namespace dkf::learn
