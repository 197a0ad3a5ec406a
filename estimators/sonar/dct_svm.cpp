// OpenCV side of the DCT + SVM frame scorer: features, standardisation, the RBF C-SVC, Platt
// scaling and the model's text form.
#include "estimators/sonar/dct_svm.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>
#include <stdexcept>

#include "core/error.hpp"

namespace sb::est {

namespace {

std::string number_text(double v, int digits) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, v);
  return buffer;
}

// "v0,v1,..." with 9 significant digits: enough for a float to read back bit for bit.
std::string join_floats(const std::vector<float>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ',';
    out += number_text(values[i], 9);
  }
  return out;
}

std::vector<float> split_floats(const learn::Checkpoint& ck, const std::string& key) {
  const std::string& text = ck.get(key);
  std::vector<float> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    char* stop = nullptr;
    const double v = std::strtod(item.c_str(), &stop);
    if (item.empty() || stop != item.c_str() + item.size() || !std::isfinite(v)) {
      throw InputError::in_file(ck.source, "header entry " + key + ": item " +
                                               std::to_string(values.size()) + " '" + item +
                                               "' is not a finite number");
    }
    values.push_back(static_cast<float>(v));
    start = end + 1;
  }
  return values;
}

// Logistic 1 / (1 + exp(z)) without overflow.
double logistic_of_minus(double z) {
  return z >= 0 ? std::exp(-z) / (1.0 + std::exp(-z)) : 1.0 / (1.0 + std::exp(z));
}

// Platt's sigmoid fit P(y = 1 | f) = 1 / (1 + exp(a f + b)) by Newton's method with backtracking
// on the regularised targets (Lin, Lin and Weng 2007, Algorithm 1).
void fit_platt(const std::vector<double>& f, const std::vector<int>& y, double& a, double& b) {
  double prior1 = 0, prior0 = 0;
  for (int label : y) (label == 1 ? prior1 : prior0) += 1;
  const double hi = (prior1 + 1) / (prior1 + 2), lo = 1 / (prior0 + 2);
  std::vector<double> t(y.size());
  for (std::size_t i = 0; i < y.size(); ++i) t[i] = y[i] == 1 ? hi : lo;
  const auto objective = [&](double A, double B) {
    double v = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double z = f[i] * A + B;
      v += z >= 0 ? t[i] * z + std::log1p(std::exp(-z)) : (t[i] - 1) * z + std::log1p(std::exp(z));
    }
    return v;
  };
  a = 0;
  b = std::log((prior0 + 1) / (prior1 + 1));
  double value = objective(a, b);
  for (int iter = 0; iter < 100; ++iter) {
    double h11 = 1e-12, h22 = 1e-12, h21 = 0, g1 = 0, g2 = 0;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double z = f[i] * a + b;
      const double p = logistic_of_minus(z), q = 1 - p;
      const double d2 = p * q, d1 = t[i] - p;
      h11 += f[i] * f[i] * d2;
      h22 += d2;
      h21 += f[i] * d2;
      g1 += f[i] * d1;
      g2 += d1;
    }
    if (std::abs(g1) < 1e-5 && std::abs(g2) < 1e-5) break;
    const double det = h11 * h22 - h21 * h21;
    const double da = -(h22 * g1 - h21 * g2) / det, db = -(-h21 * g1 + h11 * g2) / det;
    const double gd = g1 * da + g2 * db;
    double step = 1;
    while (step >= 1e-10) {
      const double na = a + step * da, nb = b + step * db, nv = objective(na, nb);
      if (nv < value + 1e-4 * step * gd) {
        a = na;
        b = nb;
        value = nv;
        break;
      }
      step /= 2;
    }
    if (step < 1e-10) break;
  }
}

}  // namespace

struct DctSvm::Impl {
  cv::Ptr<cv::ml::SVM> svm;
};

DctSvm::DctSvm() : impl_(std::make_unique<Impl>()) {}
DctSvm::~DctSvm() = default;

std::vector<float> DctSvm::features(const float* image, int rows, int cols, int block) {
  if (rows % 2 != 0 || cols % 2 != 0 || block < 2 || block > rows || block > cols) {
    throw std::invalid_argument("DCT features: image " + std::to_string(rows) + " x " +
                                std::to_string(cols) + " (even sizes) and block " +
                                std::to_string(block) + " (in [2, min(rows, cols)])");
  }
  const cv::Mat in(rows, cols, CV_32F, const_cast<float*>(image));
  cv::Mat coefficients;
  cv::dct(in, coefficients);  // orthonormal DCT-II, eq. 5.4-5.6
  std::vector<float> out;
  out.reserve(static_cast<std::size_t>(block * block - 1));
  for (int p = 0; p < block; ++p) {
    for (int q = 0; q < block; ++q) {
      if (p == 0 && q == 0) continue;
      out.push_back(std::abs(coefficients.at<float>(p, q)));
    }
  }
  return out;
}

void DctSvm::train(const std::vector<float>& features, const std::vector<int>& labels,
                   const DctSvmOptions& o) {
  const int dims = o.block * o.block - 1;
  const int n = static_cast<int>(labels.size());
  if (o.block < 2 || features.size() != static_cast<std::size_t>(n) * dims || n < 2 || !(o.c > 0) ||
      !(o.gamma >= 0) || o.folds < 2 || !(o.positive_weight > 0)) {
    throw std::invalid_argument("DCT-SVM: " + std::to_string(features.size()) +
                                " feature values for " + std::to_string(n) + " labels with block " +
                                std::to_string(o.block) +
                                ", or C, gamma, folds or class weight out of range");
  }
  block_ = o.block;
  mean_.assign(static_cast<std::size_t>(dims), 0.0f);
  scale_.assign(static_cast<std::size_t>(dims), 1.0f);
  for (int j = 0; j < dims; ++j) {
    double sum = 0, sum2 = 0;
    for (int i = 0; i < n; ++i) sum += features[static_cast<std::size_t>(i * dims + j)];
    const double mean = sum / n;
    for (int i = 0; i < n; ++i) {
      const double d = features[static_cast<std::size_t>(i * dims + j)] - mean;
      sum2 += d * d;
    }
    const double sd = std::sqrt(sum2 / n);
    mean_[static_cast<std::size_t>(j)] = static_cast<float>(mean);
    scale_[static_cast<std::size_t>(j)] = sd > 1e-12 ? static_cast<float>(sd) : 1.0f;
  }
  cv::Mat samples(n, dims, CV_32F), responses(n, 1, CV_32S);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < dims; ++j) {
      samples.at<float>(i, j) = (features[static_cast<std::size_t>(i * dims + j)] - mean_[j]) /
                                scale_[static_cast<std::size_t>(j)];
    }
    responses.at<int>(i, 0) = labels[static_cast<std::size_t>(i)];
  }
  cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
  svm->setType(cv::ml::SVM::C_SVC);
  svm->setKernel(cv::ml::SVM::RBF);
  svm->setC(o.c);
  svm->setGamma(o.gamma > 0 ? o.gamma : 1.0 / dims);
  svm->setTermCriteria(
      cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 100000, 1e-6));
  // Class weights in the order of the sorted labels 0, 1: they multiply C per class.
  svm->setClassWeights((cv::Mat_<double>(2, 1) << 1.0, o.positive_weight));
  const cv::Ptr<cv::ml::TrainData> data =
      cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, responses);
  if (o.autotune) {
    // trainAuto shuffles the folds with its own fixed-seed generator: deterministic.
    svm->trainAuto(data, o.folds);
  } else {
    svm->train(data);
  }
  impl_->svm = svm;
  c_ = svm->getC();
  gamma_ = svm->getGamma();
  platt_a_ = -1.0;
  platt_b_ = 0.0;
}

void DctSvm::calibrate(const std::vector<float>& features, const std::vector<int>& labels) {
  const std::size_t dims = static_cast<std::size_t>(feature_count());
  if (features.size() != labels.size() * dims || labels.empty()) {
    throw std::invalid_argument("DCT-SVM calibration: " + std::to_string(features.size()) +
                                " feature values for " + std::to_string(labels.size()) + " labels");
  }
  std::vector<double> f(labels.size());
  for (std::size_t i = 0; i < labels.size(); ++i) f[i] = decision(features.data() + i * dims);
  fit_platt(f, labels, platt_a_, platt_b_);
}

double DctSvm::decision(const float* feature) const {
  if (!impl_->svm) throw std::logic_error("DCT-SVM: not trained");
  const int dims = feature_count();
  cv::Mat sample(1, dims, CV_32F);
  for (int j = 0; j < dims; ++j) {
    sample.at<float>(0, j) =
        (feature[j] - mean_[static_cast<std::size_t>(j)]) / scale_[static_cast<std::size_t>(j)];
  }
  return impl_->svm->predict(sample, cv::noArray(), cv::ml::StatModel::RAW_OUTPUT);
}

double DctSvm::probability(const float* feature) const {
  return logistic_of_minus(platt_a_ * decision(feature) + platt_b_);
}

int DctSvm::support_vectors() const {
  return impl_->svm ? impl_->svm->getSupportVectors().rows : 0;
}

std::int64_t DctSvm::stored_numbers() const {
  const std::int64_t sv = support_vectors();
  return sv * feature_count() + sv + 1 + 2;
}

std::string DctSvm::save(std::map<std::string, std::string>& meta) const {
  if (!impl_->svm) throw std::logic_error("DCT-SVM: not trained");
  meta["dct.block"] = std::to_string(block_);
  meta["dct.mean"] = join_floats(mean_);
  meta["dct.scale"] = join_floats(scale_);
  meta["svm.c"] = number_text(c_, 17);
  meta["svm.gamma"] = number_text(gamma_, 17);
  meta["svm.support_vectors"] = std::to_string(support_vectors());
  meta["platt.a"] = number_text(platt_a_, 17);
  meta["platt.b"] = number_text(platt_b_, 17);
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << impl_->svm->getDefaultName() << "{";
  impl_->svm->write(fs);
  fs << "}";
  return fs.releaseAndGetString();
}

void DctSvm::load(const learn::Checkpoint& ck) {
  const double block = ck.number("dct.block");
  if (block != std::floor(block) || block < 2 || block > 1024) {
    throw InputError::in_file(
        ck.source, "dct.block=" + ck.get("dct.block") + " is not an integer in [2, 1024]");
  }
  block_ = static_cast<int>(block);
  mean_ = split_floats(ck, "dct.mean");
  scale_ = split_floats(ck, "dct.scale");
  const std::size_t dims = static_cast<std::size_t>(feature_count());
  if (mean_.size() != dims || scale_.size() != dims) {
    throw InputError::in_file(
        ck.source, "dct.mean and dct.scale hold " + std::to_string(mean_.size()) + " and " +
                       std::to_string(scale_.size()) + " values; block " + std::to_string(block_) +
                       " needs " + std::to_string(dims));
  }
  for (float s : scale_) {
    if (!(s > 0)) throw InputError::in_file(ck.source, "dct.scale holds a value <= 0");
  }
  c_ = ck.number("svm.c");
  gamma_ = ck.number("svm.gamma");
  platt_a_ = ck.number("platt.a");
  platt_b_ = ck.number("platt.b");
  cv::Ptr<cv::ml::SVM> svm;
  try {
    cv::FileStorage fs(ck.tensors, cv::FileStorage::READ | cv::FileStorage::MEMORY);
    svm = cv::ml::SVM::create();
    svm->read(fs.getFirstTopLevelNode());
  } catch (const cv::Exception& e) {
    throw InputError::in_file(ck.source, "the SVM model does not read back: " + e.msg);
  }
  if (!svm->isTrained() || svm->getVarCount() != static_cast<int>(dims)) {
    throw InputError::in_file(
        ck.source,
        "the SVM model takes " + std::to_string(svm->isTrained() ? svm->getVarCount() : 0) +
            " features; block " + std::to_string(block_) + " gives " + std::to_string(dims));
  }
  impl_->svm = svm;
}

}  // namespace sb::est
