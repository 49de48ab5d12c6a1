#include "harc/can/cannelloni.hpp"

#include <gtest/gtest.h>

#include "harc/can/error.hpp"

namespace harc::can::cannelloni {
namespace {

using Bytes = std::vector<uint8_t>;

TEST(Cannelloni, EncodesClassicFrameByteExact) {
  const CanFrame f = CanFrame::make(0x181, {0x37, 0x02, 0x10});
  const Bytes pkt = encode_packet(7, &f, 1);
  const Bytes expected = {0x02, 0x00, 0x07, 0x00, 0x01,  // v2, DATA, seq 7, count 1
                          0x00, 0x00, 0x01, 0x81, 0x03, 0x37, 0x02, 0x10};
  EXPECT_EQ(pkt, expected);
}

TEST(Cannelloni, EncodesExtendedRtrAndFdByteExact) {
  CanFrame ext = CanFrame::make(0, {0xAA});
  ext.extended = true;
  ext.id = 0x12345678 & kEffMask;
  CanFrame rtr = CanFrame::make(0x701, {});
  rtr.rtr = true;
  rtr.len = 1;  // RTR carries a dlc but no data section
  CanFrame fd = CanFrame::make(0x10, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12});
  fd.fd = true;
  fd.fd_flags = kFdBrs;
  const CanFrame frames[] = {ext, rtr, fd};
  const Bytes pkt = encode_packet(0xFF, frames, 3);
  const Bytes expected = {
      0x02, 0x00, 0xFF, 0x00, 0x03, 0x92, 0x34, 0x56, 0x78, 0x01, 0xAA,  // EFF flag | id
      0x40, 0x00, 0x07, 0x01, 0x01,                                      // RTR, len 1, no data
      0x00, 0x00, 0x00, 0x10, 0x8C, 0x01,                                // len 12 | FD, BRS
      1,    2,    3,    4,    5,    6,    7,    8,    9,    10,   11,   12};
  EXPECT_EQ(pkt, expected);
  const DecodedPacket d = decode_packet(pkt.data(), pkt.size());
  ASSERT_EQ(d.status, DecodeStatus::kOk) << d.error;
  EXPECT_EQ(d.seq, 0xFF);
  ASSERT_EQ(d.frames.size(), 3u);
  EXPECT_EQ(d.frames[0], ext);
  EXPECT_EQ(d.frames[1], rtr);
  EXPECT_EQ(d.frames[2], fd);
}

TEST(Cannelloni, ErrorFramesCrossTheWire) {
  CanFrame e;
  e.error = true;
  e.id = err::kBusOff;
  e.len = 8;
  const Bytes pkt = encode_packet(0, &e, 1);
  EXPECT_EQ(pkt[5], 0x20);
  EXPECT_EQ(pkt[8], 0x40);
  const DecodedPacket d = decode_packet(pkt.data(), pkt.size());
  ASSERT_EQ(d.frames.size(), 1u);
  EXPECT_TRUE(d.frames[0].error);
  EXPECT_EQ(d.frames[0].id, err::kBusOff);
}

TEST(Cannelloni, RejectsMalformedPacketsWithReasons) {
  const Bytes short_pkt = {0x02, 0x00};
  EXPECT_EQ(decode_packet(short_pkt.data(), short_pkt.size()).status, DecodeStatus::kTooShort);
  const Bytes v1 = {0x01, 0x00, 0x00, 0x00, 0x00};
  EXPECT_EQ(decode_packet(v1.data(), v1.size()).status, DecodeStatus::kBadVersion);
  const Bytes op = {0x02, 0x07, 0x00, 0x00, 0x00};
  EXPECT_EQ(decode_packet(op.data(), op.size()).status, DecodeStatus::kBadOpcode);
  // count says 2, only one complete frame present: the packet is dropped whole.
  const Bytes trunc = {0x02, 0x00, 0x01, 0x00, 0x02, 0x00, 0x00, 0x01, 0x81,
                       0x01, 0x55, 0x00, 0x00, 0x01, 0x81, 0x02, 0x00};
  const DecodedPacket t = decode_packet(trunc.data(), trunc.size());
  EXPECT_EQ(t.status, DecodeStatus::kTruncated);
  EXPECT_TRUE(t.frames.empty()) << "the complete first frame is not delivered";
  EXPECT_EQ(t.opcode, kOpInvalid);
  EXPECT_NE(t.error.find("frame 2 of 2"), std::string::npos) << t.error;
  // A count the bytes cannot hold (5 bytes a frame at least) is refused up front.
  const Bytes huge = {0x02, 0x00, 0x01, 0xFF, 0xFF, 0x00, 0x00, 0x01, 0x81, 0x00};
  const DecodedPacket h = decode_packet(huge.data(), huge.size());
  EXPECT_EQ(h.status, DecodeStatus::kTruncated);
  EXPECT_NE(h.error.find("65535 frames announced"), std::string::npos) << h.error;
  const Bytes dlc9 = {0x02, 0x00, 0x01, 0x00, 0x01, 0x00, 0x00, 0x01, 0x81, 0x09,
                      1,    2,    3,    4,    5,    6,    7,    8,    9};
  const DecodedPacket b = decode_packet(dlc9.data(), dlc9.size());
  EXPECT_EQ(b.status, DecodeStatus::kInvalidFrame);
  EXPECT_NE(b.error.find("exceeds 8"), std::string::npos) << b.error;
  const Bytes trailing = {0x02, 0x00, 0x01, 0x00, 0x00, 0xAB};
  EXPECT_EQ(decode_packet(trailing.data(), trailing.size()).status, DecodeStatus::kTrailingBytes);
}

TEST(Cannelloni, MalformedPacketDeliversNothingOfWhatPrecededTheFault) {
  // An EMCY from drive 1 (0x081, error code 0x8130), then junk where the second frame should
  // be: nothing of it may reach the master, and the opcode is not DATA.
  const Bytes emcy_then_junk = {0x02, 0x00, 0x05, 0x00, 0x02, 0x00, 0x00, 0x00,
                                0x81, 0x08, 0x30, 0x81, 0x11, 0,    0,    0,
                                0,    0,    0xDE, 0xAD, 0xBE, 0xEF, 0x77};
  const DecodedPacket d = decode_packet(emcy_then_junk.data(), emcy_then_junk.size());
  EXPECT_EQ(d.status, DecodeStatus::kInvalidFrame) << d.error;
  EXPECT_TRUE(d.frames.empty());
  EXPECT_NE(d.opcode, kOpData);
  // Trailing bytes after an otherwise valid packet: dropped whole as well.
  Bytes trailing = emcy_then_junk;
  trailing[4] = 0x01;
  trailing.resize(18 + 1);
  const DecodedPacket t = decode_packet(trailing.data(), trailing.size());
  EXPECT_EQ(t.status, DecodeStatus::kTrailingBytes);
  EXPECT_TRUE(t.frames.empty());
  // The same EMCY alone decodes.
  trailing.resize(18);
  const DecodedPacket ok = decode_packet(trailing.data(), trailing.size());
  ASSERT_EQ(ok.status, DecodeStatus::kOk) << ok.error;
  EXPECT_EQ(ok.opcode, kOpData);
  ASSERT_EQ(ok.frames.size(), 1u);
  EXPECT_EQ(ok.frames[0].id, 0x081u);
}

TEST(Cannelloni, EncodeRefusesInvalidFrames) {
  CanFrame f = CanFrame::make(0x100, {});
  f.len = 9;
  EXPECT_THROW(encode_packet(0, &f, 1), Error);
}

TEST(Cannelloni, StreamDecoderHandlesHandshakeAndSplits) {
  Bytes stream(kTcpHandshake.begin(), kTcpHandshake.end());
  const CanFrame a = CanFrame::make(0x601, {0x40, 0x41, 0x60, 0x00, 0, 0, 0, 0});
  CanFrame b = CanFrame::make(0x80, {});
  append_frame(stream, a);
  append_frame(stream, b);
  // Feed one byte at a time: every split point must work.
  StreamDecoder dec;
  std::vector<CanFrame> out;
  for (uint8_t byte : stream) ASSERT_TRUE(dec.feed(&byte, 1, out)) << dec.error();
  EXPECT_TRUE(dec.handshake_done());
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0], a);
  EXPECT_EQ(out[1], b);
}

TEST(Cannelloni, StreamDecoderRejectsBadHandshakeAndFrames) {
  const std::string bad = "HELLOv1";
  StreamDecoder dec;
  std::vector<CanFrame> out;
  EXPECT_FALSE(dec.feed(reinterpret_cast<const uint8_t*>(bad.data()), bad.size(), out));
  EXPECT_TRUE(dec.failed());
  StreamDecoder dec2;
  Bytes s(kTcpHandshake.begin(), kTcpHandshake.end());
  const Bytes frame = {0x00, 0x00, 0x01, 0x00, 0x0A};  // classic len 10
  s.insert(s.end(), frame.begin(), frame.end());
  EXPECT_FALSE(dec2.feed(s.data(), s.size(), out));
  EXPECT_NE(dec2.error().find("invalid frame"), std::string::npos);
  EXPECT_TRUE(out.empty());
}

}  // namespace
}  // namespace harc::can::cannelloni
