#include "helix/security/pki.hpp"

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <ctime>
#include <limits>
#include <stdexcept>

#include "helix/input_error.hpp"

namespace helix::security {

TimePoint current_time() {
  return std::chrono::floor<std::chrono::seconds>(std::chrono::system_clock::now());
}

std::string utc_text(TimePoint t, const char* format) {
  const time_t seconds = static_cast<time_t>(t.time_since_epoch().count());
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char text[64];
  std::strftime(text, sizeof text, format, &tm);
  return text;
}

namespace {

// What OpenSSL said last (its error queue), then the queue is cleared for the next call.
std::string openssl_reason() {
  const unsigned long code = ERR_peek_last_error();
  ERR_clear_error();
  if (code == 0) return "no detail from OpenSSL";
  char text[256];
  ERR_error_string_n(code, text, sizeof text);
  return text;
}

// OpenSSL itself failed (not the input): std::runtime_error, exit status 1 in the tools.
[[noreturn]] void fail(const std::string& what) {
  throw std::runtime_error("openssl: " + what + ": " + openssl_reason());
}

struct BioFree {
  void operator()(BIO* bio) const { BIO_free_all(bio); }
};
using Bio = std::unique_ptr<BIO, BioFree>;

struct StoreFree {
  void operator()(X509_STORE* store) const { X509_STORE_free(store); }
};
using Store = std::unique_ptr<X509_STORE, StoreFree>;

struct Pkcs7Free {
  void operator()(PKCS7* p7) const { PKCS7_free(p7); }
};

Bio memory_bio() {
  Bio bio(BIO_new(BIO_s_mem()));
  if (!bio) fail("cannot allocate a memory buffer");
  return bio;
}

Bio read_only_bio(const std::string& text) {
  Bio bio(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())));
  if (!bio) fail("cannot allocate a memory buffer");
  return bio;
}

std::string contents(BIO* bio) {
  char* data = nullptr;
  const long size = BIO_get_mem_data(bio, &data);
  return size > 0 ? std::string(data, static_cast<size_t>(size)) : std::string();
}

Bio read_file_bio(const std::string& file) {
  Bio bio(BIO_new_file(file.c_str(), "r"));
  if (!bio) {
    ERR_clear_error();
    throw InputError(file, 0, "", "cannot open the file");
  }
  return bio;
}

Store store_of(const Certificate& trusted) {
  Store store(X509_STORE_new());
  if (!store || X509_STORE_add_cert(store.get(), trusted.get()) != 1) fail("cannot build a trust store");
  return store;
}

// Not system_clock::to_time_t, which goes through nanoseconds and wraps past 2262.
time_t to_time_t(TimePoint t) { return static_cast<time_t>(t.time_since_epoch().count()); }

TimePoint from_time_t(time_t t) { return TimePoint(std::chrono::seconds(t)); }

[[noreturn]] void refuse_days(const std::string& field, const std::string& given, int most) {
  throw InputError("", 0, field,
                   "must be 1.." + std::to_string(most) + " (certificates cannot be valid past " +
                       utc_text(kLastValidTime, "%Y-%m-%d") + "), got " + given);
}

struct NameFree {
  void operator()(X509_NAME* name) const { X509_NAME_free(name); }
};

std::unique_ptr<X509_NAME, NameFree> make_name(const Subject& subject) {
  std::unique_ptr<X509_NAME, NameFree> name(X509_NAME_new());
  auto add = [&](const char* field, const std::string& value) {
    if (X509_NAME_add_entry_by_txt(name.get(), field, MBSTRING_UTF8,
                                   reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1,
                                   0) != 1) {
      fail("cannot set the subject's " + std::string(field) + " to '" + value + "'");
    }
  };
  if (!name) fail("cannot allocate a subject name");
  add("O", "helix");
  add("OU", subject.unit);
  add("CN", subject.common_name);
  return name;
}

void add_extension(X509* certificate, X509V3_CTX& context, int nid, const char* value) {
  X509_EXTENSION* extension = X509V3_EXT_conf_nid(nullptr, &context, nid, value);
  if (extension == nullptr) fail(std::string("cannot make the extension ") + value);
  const int added = X509_add_ext(certificate, extension, -1);
  X509_EXTENSION_free(extension);
  if (added != 1) fail(std::string("cannot add the extension ") + value);
}

// The fields every helix certificate shares; issuer == nullptr: self-signed.
Certificate build_certificate(const Subject& subject, const PrivateKey& subject_key,
                              const Validity& validity, const Certificate* issuer,
                              const PrivateKey& signing_key, bool is_ca) {
  Certificate certificate(X509_new());
  X509* x = certificate.get();
  if (x == nullptr) fail("cannot allocate a certificate");
  if (X509_set_version(x, 2) != 1) fail("cannot set the certificate version");
  // A random positive serial of 127 bits: unique without keeping a counter (RFC 5280 allows
  // up to 20 octets).
  BIGNUM* serial = BN_new();
  const bool serial_ok = serial != nullptr && BN_rand(serial, 127, BN_RAND_TOP_ANY, BN_RAND_BOTTOM_ANY) == 1 &&
                         BN_to_ASN1_INTEGER(serial, X509_get_serialNumber(x)) != nullptr;
  BN_free(serial);
  if (!serial_ok) fail("cannot draw a serial number");
  if (ASN1_TIME_set(X509_getm_notBefore(x), to_time_t(validity.not_before)) == nullptr ||
      ASN1_TIME_set(X509_getm_notAfter(x), to_time_t(validity.not_after)) == nullptr) {
    fail("cannot set the validity");
  }
  const auto name = make_name(subject);
  if (X509_set_subject_name(x, name.get()) != 1) fail("cannot set the subject");
  X509_NAME* issuer_name = issuer != nullptr ? X509_get_subject_name(issuer->get()) : name.get();
  if (X509_set_issuer_name(x, issuer_name) != 1) fail("cannot set the issuer");
  if (X509_set_pubkey(x, subject_key.get()) != 1) fail("cannot set the public key");

  X509V3_CTX context;
  X509V3_set_ctx_nodb(&context);
  X509V3_set_ctx(&context, issuer != nullptr ? issuer->get() : x, x, nullptr, nullptr, 0);
  if (is_ca) {
    add_extension(x, context, NID_basic_constraints, "critical,CA:TRUE");
    // digitalSignature: the CA signs S/MIME documents (OpenSSL's S/MIME signer check wants
    // it); keyCertSign: it issues certificates.
    add_extension(x, context, NID_key_usage, "critical,digitalSignature,keyCertSign");
  } else {
    add_extension(x, context, NID_basic_constraints, "critical,CA:FALSE");
    add_extension(x, context, NID_key_usage, "critical,digitalSignature");
  }
  add_extension(x, context, NID_subject_key_identifier, "hash");
  add_extension(x, context, NID_authority_key_identifier, "keyid:always");
  if (X509_sign(x, signing_key.get(), EVP_sha256()) == 0) fail("cannot sign the certificate");
  return certificate;
}

}  // namespace

void PrivateKey::Free::operator()(evp_pkey_st* key) const { EVP_PKEY_free(key); }
PrivateKey::PrivateKey(evp_pkey_st* key) : key_(key) {}

void Certificate::Free::operator()(x509_st* certificate) const { X509_free(certificate); }
Certificate::Certificate(x509_st* certificate) : certificate_(certificate) {}

int max_validity_days(TimePoint now) {
  constexpr std::int64_t kDay = 24 * 60 * 60;
  const std::int64_t days = (kLastValidTime - now).count() / kDay;
  return static_cast<int>(std::clamp<std::int64_t>(days, 0, std::numeric_limits<int>::max()));
}

Validity validity_for_days(int days, TimePoint now, const std::string& field) {
  const int most = max_validity_days(now);
  if (days < 1 || days > most) refuse_days(field, std::to_string(days), most);
  // In 64-bit seconds: hours(24) * days overflows where hours are 32 bits (the standard allows
  // it), and nanoseconds of system_clock overflow past 2262.
  return {now - std::chrono::minutes(1), now + std::chrono::seconds(std::int64_t{days} * 24 * 60 * 60)};
}

int parse_validity_days(const std::string& text, const std::string& field, TimePoint now) {
  const int most = max_validity_days(now);
  const char* end = text.data() + text.size();
  long long days = 0;
  const auto [stop, error] = std::from_chars(text.data(), end, days);
  if (error != std::errc() || stop != end || days < 1 || days > most) refuse_days(field, text, most);
  return static_cast<int>(days);
}

PrivateKey generate_key() {
  PrivateKey key(EVP_EC_gen("prime256v1"));
  if (!key) fail("cannot generate an ECDSA prime256v1 key");
  return key;
}

Certificate make_ca_certificate(const PrivateKey& key, const Subject& subject, const Validity& validity) {
  return build_certificate(subject, key, validity, nullptr, key, true);
}

Certificate issue_certificate(const Certificate& ca, const PrivateKey& ca_key, const PrivateKey& subject_key,
                              const Subject& subject, const Validity& validity) {
  return build_certificate(subject, subject_key, validity, &ca, ca_key, false);
}

std::string to_pem(const PrivateKey& key) {
  Bio out = memory_bio();
  if (PEM_write_bio_PrivateKey(out.get(), key.get(), nullptr, nullptr, 0, nullptr, nullptr) != 1) {
    fail("cannot encode the private key");
  }
  return contents(out.get());
}

std::string to_pem(const Certificate& certificate) {
  Bio out = memory_bio();
  if (PEM_write_bio_X509(out.get(), certificate.get()) != 1) fail("cannot encode the certificate");
  return contents(out.get());
}

PrivateKey read_private_key(const std::string& file) {
  Bio in = read_file_bio(file);
  PrivateKey key(PEM_read_bio_PrivateKey(in.get(), nullptr, nullptr, nullptr));
  if (!key) throw InputError(file, 0, "", "not a PEM private key (" + openssl_reason() + ")");
  // A key whose private half was damaged still loads with its stored public half, and so still
  // matches its certificate (X509_check_private_key compares public halves): only the pairwise
  // check sees it, where otherwise every handshake would fail without a word.
  EVP_PKEY_CTX* context = EVP_PKEY_CTX_new_from_pkey(nullptr, key.get(), nullptr);
  if (context == nullptr) fail("cannot set up the private key check");
  const bool valid = EVP_PKEY_check(context) == 1;
  EVP_PKEY_CTX_free(context);
  if (!valid) throw InputError(file, 0, "", "not a valid private key (" + openssl_reason() + ")");
  return key;
}

Certificate read_certificate(const std::string& file) {
  Bio in = read_file_bio(file);
  Certificate certificate(PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr));
  if (!certificate) throw InputError(file, 0, "", "not a PEM certificate (" + openssl_reason() + ")");
  return certificate;
}

std::string subject_text(const Certificate& certificate) {
  Bio out = memory_bio();
  // The flags Fast DDS prints the identity's subject with before comparing it to the grant.
  X509_NAME_print_ex(out.get(), X509_get_subject_name(certificate.get()), 0,
                     XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return contents(out.get());
}

std::string subject_entry(const Certificate& certificate, const char* short_name) {
  X509_NAME* name = X509_get_subject_name(certificate.get());
  const int index = X509_NAME_get_index_by_NID(name, OBJ_txt2nid(short_name), -1);
  if (index < 0) return "";
  unsigned char* utf8 = nullptr;
  const int length = ASN1_STRING_to_UTF8(&utf8, X509_NAME_ENTRY_get_data(X509_NAME_get_entry(name, index)));
  if (length < 0) return "";
  std::string value(reinterpret_cast<char*>(utf8), static_cast<size_t>(length));
  OPENSSL_free(utf8);
  return value;
}

TimePoint not_after(const Certificate& certificate) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(X509_get0_notAfter(certificate.get()), &tm) != 1) fail("cannot read notAfter");
  return from_time_t(timegm(&tm));
}

bool same_certificate(const Certificate& a, const Certificate& b) { return X509_cmp(a.get(), b.get()) == 0; }

bool key_matches(const Certificate& certificate, const PrivateKey& key) {
  const bool matches = X509_check_private_key(certificate.get(), key.get()) == 1;
  ERR_clear_error();
  return matches;
}

std::string verification_problem(const Certificate& certificate, const Certificate& ca, TimePoint at) {
  Store store = store_of(ca);
  X509_STORE_CTX* context = X509_STORE_CTX_new();
  if (context == nullptr || X509_STORE_CTX_init(context, store.get(), certificate.get(), nullptr) != 1) {
    X509_STORE_CTX_free(context);
    fail("cannot set up certificate verification");
  }
  X509_STORE_CTX_set_time(context, 0, to_time_t(at));
  const bool ok = X509_verify_cert(context) == 1;
  const std::string problem = ok ? "" : X509_verify_cert_error_string(X509_STORE_CTX_get_error(context));
  X509_STORE_CTX_free(context);
  ERR_clear_error();
  return problem;
}

std::string smime_sign(const std::string& text, const Certificate& signer, const PrivateKey& key) {
  // What `openssl smime -sign -text` writes, and what Fast DDS's SMIME_read_PKCS7 /
  // PKCS7_verify(..., PKCS7_TEXT) reads back.
  const int flags = PKCS7_DETACHED | PKCS7_STREAM | PKCS7_TEXT;
  Bio in = read_only_bio(text);
  std::unique_ptr<PKCS7, Pkcs7Free> p7(PKCS7_sign(signer.get(), key.get(), nullptr, in.get(), flags));
  if (!p7) fail("cannot sign the document");
  Bio out = memory_bio();
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) fail("cannot write the S/MIME document");
  return contents(out.get());
}

SignedDocument smime_verify(const std::string& smime, const Certificate& trusted) {
  SignedDocument result;
  Bio in = read_only_bio(smime);
  BIO* data = nullptr;
  std::unique_ptr<PKCS7, Pkcs7Free> p7(SMIME_read_PKCS7(in.get(), &data));
  Bio signed_data(data);
  if (!p7) {
    result.problem = "not an S/MIME signed document (" + openssl_reason() + ")";
    return result;
  }
  if (STACK_OF(X509)* signers = PKCS7_get0_signers(p7.get(), nullptr, 0); signers != nullptr) {
    if (sk_X509_num(signers) > 0) {
      X509* first = sk_X509_value(signers, 0);
      X509_up_ref(first);
      result.signer = Certificate(first);
    }
    sk_X509_free(signers);
  }
  ERR_clear_error();
  Store store = store_of(trusted);
  Bio out = memory_bio();
  if (PKCS7_verify(p7.get(), nullptr, store.get(), signed_data.get(), out.get(), PKCS7_TEXT) != 1) {
    result.problem = "the signature does not verify (" + openssl_reason() + ")";
    return result;
  }
  result.content = contents(out.get());
  return result;
}

}  // namespace helix::security
