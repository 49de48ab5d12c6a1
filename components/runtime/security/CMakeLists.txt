# harc::security — DDS-Security material without DDS: the keystore (CA, identity
# certificates, signed governance and permissions documents, SROS2's layout) and the
# start-up check of an enclave. OpenSSL's libcrypto does the cryptography; tinyxml2 reads
# permissions documents. The runtime's participant builder links it; so does `harc security`.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(tinyxml2 REQUIRED)
harc_library(harc_security SHARED ALIAS harc::security
  SOURCES
    src/documents.cpp
    src/enclave.cpp
    src/keystore.cpp
    src/pki.cpp
  PRIVATE_DEPS OpenSSL::Crypto tinyxml2::tinyxml2)

harc_test(security_keystore_test SOURCES test/keystore_test.cpp DEPS harc::security)
harc_test(security_documents_test SOURCES test/documents_test.cpp DEPS harc::security)
