#include "harc/can/canopen.hpp"

#include <gtest/gtest.h>

#include "harc/can/error.hpp"

namespace harc::can::canopen {
namespace {

TEST(Canopen, NmtSyncHeartbeatFramesByteExact) {
  EXPECT_EQ(nmt(NmtCommand::kStart, 1), CanFrame::make(0x000, {0x01, 0x01}));
  EXPECT_EQ(nmt(NmtCommand::kPreOperational, 0), CanFrame::make(0x000, {0x80, 0x00}));
  EXPECT_EQ(nmt(NmtCommand::kResetCommunication, 5), CanFrame::make(0x000, {0x82, 0x05}));
  EXPECT_EQ(sync(), CanFrame::make(0x080, {}));
  EXPECT_EQ(sync(3), CanFrame::make(0x080, {0x03}));
  EXPECT_EQ(heartbeat(0x7F, NmtState::kOperational), CanFrame::make(0x77F, {0x05}));
  EXPECT_EQ(decode_heartbeat(CanFrame::make(0x701, {0x7F})), NmtState::kPreOperational);
  EXPECT_EQ(decode_heartbeat(CanFrame::make(0x701, {0x00})), NmtState::kBootUp);
  EXPECT_EQ(decode_heartbeat(CanFrame::make(0x701, {0x85})), NmtState::kOperational)
      << "toggle bit";
  EXPECT_FALSE(decode_heartbeat(CanFrame::make(0x701, {0x05, 0x00}))) << "wrong DLC";
  EXPECT_FALSE(decode_heartbeat(CanFrame::make(0x701, {0x33}))) << "no such state";
}

TEST(Canopen, ClassifiesPredefinedConnectionSet) {
  EXPECT_EQ(classify(CanFrame::make(0x000, {1, 0})).function, Function::kNmt);
  EXPECT_EQ(classify(CanFrame::make(0x080, {})).function, Function::kSync);
  auto c = classify(CanFrame::make(0x081, {}));
  EXPECT_EQ(c.function, Function::kEmcy);
  EXPECT_EQ(c.node, 1);
  c = classify(CanFrame::make(0x382, {}));
  EXPECT_EQ(c.function, Function::kTpdo);
  EXPECT_EQ(c.pdo, 3);
  EXPECT_EQ(c.node, 2);
  c = classify(CanFrame::make(0x501, {}));
  EXPECT_EQ(c.function, Function::kRpdo);
  EXPECT_EQ(c.pdo, 4);
  EXPECT_EQ(classify(CanFrame::make(0x5FF, {})).function, Function::kSdoResponse);
  EXPECT_EQ(classify(CanFrame::make(0x67F, {})).function, Function::kSdoRequest);
  EXPECT_EQ(classify(CanFrame::make(0x77F, {})).function, Function::kHeartbeat);
  EXPECT_EQ(classify(CanFrame::make(0x100, {})).function, Function::kUnknown) << "TIME is not ours";
  EXPECT_EQ(classify(CanFrame::make(0x780, {})).function, Function::kUnknown) << "node 0";
}

TEST(Canopen, SdoDownloadCommandsFromCia301Table) {
  // 0x2F / 0x2B / 0x27 / 0x23 for 1 / 2 / 3 / 4 bytes; index little-endian.
  EXPECT_EQ(sdo_download(1, 0x6060, 0, 10, 1),
            CanFrame::make(0x601, {0x2F, 0x60, 0x60, 0x00, 0x0A, 0x00, 0x00, 0x00}));
  EXPECT_EQ(sdo_download(2, 0x1017, 0, 20, 2),
            CanFrame::make(0x602, {0x2B, 0x17, 0x10, 0x00, 0x14, 0x00, 0x00, 0x00}));
  EXPECT_EQ(sdo_download(3, 0x2000, 1, 0x00ABCDEF, 3),
            CanFrame::make(0x603, {0x27, 0x00, 0x20, 0x01, 0xEF, 0xCD, 0xAB, 0x00}));
  EXPECT_EQ(sdo_download(1, 0x1A00, 1, 0x60410010, 4),
            CanFrame::make(0x601, {0x23, 0x00, 0x1A, 0x01, 0x10, 0x00, 0x41, 0x60}));
  EXPECT_EQ(sdo_upload(1, 0x6041, 0),
            CanFrame::make(0x601, {0x40, 0x41, 0x60, 0x00, 0x00, 0x00, 0x00, 0x00}));
  EXPECT_THROW(sdo_download(1, 0x6060, 0, 1, 5), Error);
}

TEST(Canopen, SdoResponsesDecode) {
  auto r = decode_sdo_response(CanFrame::make(0x581, {0x60, 0x60, 0x60, 0x00, 0, 0, 0, 0}));
  EXPECT_EQ(r.kind, SdoResponse::Kind::kDownloadDone);
  EXPECT_EQ(r.index, 0x6060);
  r = decode_sdo_response(CanFrame::make(0x581, {0x4B, 0x41, 0x60, 0x00, 0x37, 0x02, 0xFF, 0xFF}));
  EXPECT_EQ(r.kind, SdoResponse::Kind::kUploadData);
  EXPECT_EQ(r.size, 2);
  EXPECT_EQ(r.value, 0x0237u) << "bytes beyond the indicated size are ignored";
  r = decode_sdo_response(CanFrame::make(0x581, {0x43, 0x64, 0x60, 0x00, 0x78, 0x56, 0x34, 0x12}));
  EXPECT_EQ(r.size, 4);
  EXPECT_EQ(r.value, 0x12345678u);
  r = decode_sdo_response(CanFrame::make(0x581, {0x4F, 0x61, 0x60, 0x00, 0x0A, 0, 0, 0}));
  EXPECT_EQ(r.size, 1);
  EXPECT_EQ(r.value, 10u);
  r = decode_sdo_response(CanFrame::make(0x581, {0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x02, 0x06}));
  EXPECT_EQ(r.kind, SdoResponse::Kind::kAbort);
  EXPECT_EQ(r.value, abort::kNoObject);
  EXPECT_EQ(describe_abort(r.value), "object does not exist in the object dictionary");
  r = decode_sdo_response(CanFrame::make(0x581, {0x60, 0x60}));
  EXPECT_EQ(r.kind, SdoResponse::Kind::kMalformed);
  EXPECT_NE(r.error.find("8 bytes"), std::string::npos);
  r = decode_sdo_response(CanFrame::make(0x581, {0x41, 0x08, 0x10, 0x00, 0x10, 0, 0, 0}));
  EXPECT_EQ(r.kind, SdoResponse::Kind::kMalformed) << "segmented upload";
  EXPECT_EQ(sdo_abort(0x601, 0x6060, 0, abort::kTimeout),
            CanFrame::make(0x601, {0x80, 0x60, 0x60, 0x00, 0x00, 0x00, 0x04, 0x05}));
}

TEST(Canopen, EmcyDecodes) {
  const auto e = decode_emcy(CanFrame::make(0x081, {0x30, 0x81, 0x11, 1, 2, 3, 4, 5}));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, 0x8130);
  EXPECT_EQ(e->error_register, 0x11);
  EXPECT_EQ(e->manufacturer[4], 5);
  EXPECT_EQ(describe_emcy(0x8130), "0x8130 life guard / heartbeat error");
  EXPECT_EQ(describe_emcy(0x2310), "0x2310 current");
  EXPECT_EQ(describe_emcy(0x4210), "0x4210 temperature");
  EXPECT_FALSE(decode_emcy(CanFrame::make(0x081, {0x30, 0x81})));
}

}  // namespace
}  // namespace harc::can::canopen
