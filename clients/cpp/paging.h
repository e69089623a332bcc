// Following a paged RPC (QueryResults, List) to the end, or to the number of items wanted.
#pragma once

#include <grpcpp/client_context.h>
#include <grpcpp/support/status.h>

#include "connection.h"

namespace kerf::client {

// Asks `call(context, request, page)` for one page after another, each for what is still
// wanted (wanted 0: every item, in pages of the server's size), and moves every page's
// `items(page)` (its repeated field) into `items(all)`, until a page comes without a
// next_page_token or `wanted` items are in. The first failed call's status is returned.
template <class Request, class Page, class Call, class Items>
grpc::Status read_pages(Request request, int wanted, Call call, Items items, Page& all) {
  do {
    request.set_limit(wanted > 0 ? wanted - items(all)->size() : 0);
    grpc::ClientContext context;
    set_unary_deadline(context);
    Page page;
    if (const grpc::Status status = call(context, request, &page); !status.ok()) return status;
    for (auto& item : *items(page)) *items(all)->Add() = std::move(item);
    request.set_page_token(page.next_page_token());
  } while (!request.page_token().empty() && (wanted == 0 || items(all)->size() < wanted));
  return grpc::Status::OK;
}

}  // namespace kerf::client
